#pragma once
// A recorded run's sieve analysis after the test under another fragment rule. The fragments are
// bookkeeping (MODEL.md §6: the DEM particle keeps its size), so a fragment rule changes no
// simulation: the run's fracture records and its drawn specimen give the analysis under any rule
// without a new run. The diagnosis screens the fragment candidates this way, at no cost (issue 16).

#include "io/experiment.hpp"
#include "io/simulation.hpp"

namespace ugm {

// `run` with retained_after_percent and bg_percent as `rule` (its fragments variant and that
// variant's parameters; nothing else of it is read) would have sieved them, and rule's fragment
// variant and parameters in its parameters. The specimen's diameters are drawn again from the
// run's packing seed (specimen_diameters), the fractured particles' sizes and fracture counts come
// from the run's records. Throws std::runtime_error, naming the run's seed and the largest
// difference, when the run's own rule does not reproduce its recorded analysis to 1e-9 percent
// points: then the record cannot be re-sieved, and the caller simulates instead.
RunResult resieved(const Experiment& experiment, const RunResult& run, const ModelParameters& rule);

}  // namespace ugm
