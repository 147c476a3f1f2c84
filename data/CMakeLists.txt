# data/: dataset format, writer and frame readers (DESIGN.md section 2: vision
# value types and OpenCV only; never sim/).
beamguide_module(beamguide_data
  SOURCES dataset.cc csv.cc raw_frames.cc dataset_writer.cc frame_source.cc prefetch_source.cc bench_runner.cc
  LINK beamguide_common beamguide_vision ${OpenCV_LIBS} yaml-cpp Threads::Threads)
