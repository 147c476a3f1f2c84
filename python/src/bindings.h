// The parts of the _core module, one function per source file.
#pragma once

#include <pybind11/pybind11.h>

namespace beamguide::python {

void BindVision(pybind11::module_& m);
void BindSim(pybind11::module_& m);
void BindData(pybind11::module_& m);
void BindBench(pybind11::module_& m);

}  // namespace beamguide::python
