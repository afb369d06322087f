// The engine, analysis and app tests run on one OpenMP thread unless a test asks for
// more: the machines that run them are shared, and a parallel region's barrier on a busy
// core costs more than a small test's whole step. Results do not depend on the count (see
// simulation_test.cc, ThreadCountDoesNotChangeTheResult).
#ifdef _OPENMP
#include <omp.h>

namespace furrow {
namespace {

const bool kSingleThread = [] {
  omp_set_num_threads(1);
  return true;
}();

}  // namespace
}  // namespace furrow
#endif
