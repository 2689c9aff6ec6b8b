#pragma once
// Checks of a case's initial state that need the run's own machinery (a force pass), made before
// anything is written: particles placed overlapping each other or a wall beyond the overlap
// guard would stop the run at its first step, so the case is refused as bad input instead.
#include "sandglass/io/case_file.hpp"

namespace sg {

// Throws InputError naming the case file, the line of its particles / fill / walls section and
// the pair, when the initial overlap exceeds guards.max_overlap_fraction.
void check_start_overlaps(const Case& c);

}  // namespace sg
