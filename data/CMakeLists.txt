# data/: dataset format, writer and frame readers (DESIGN.md section 2: vision
# value types and OpenCV only; never sim/).
beamguide_module(beamguide_data data
  SOURCES dataset.cc csv.cc raw_frames.cc dataset_writer.cc frame_source.cc prefetch_source.cc bench_runner.cc table.cc
    bench_agreement.cc detections_file.cc png_file.cc library_messages.cc
  PUBLIC beamguide_common beamguide_vision opencv_core yaml-cpp
  PRIVATE ${OpenCV_LIBS} Threads::Threads ZLIB::ZLIB PNG::PNG)
# FFmpeg's messages about a bad video go into our error (library_messages.cc)
target_link_libraries(beamguide_data PRIVATE PkgConfig::AVUTIL)
