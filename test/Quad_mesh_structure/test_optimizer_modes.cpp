// The optimizer's modes beside the plain greedy run, in a translation unit of their own so that
// the two halves of the optimizer's tests compile at once (each instantiation of the optimizer
// costs minutes under the sanitizers): stopping a run (visitor, time limit), the score, filter
// and stop policies, and the quad-loop reduction.
#include "optimizer_stop_tests.h"
#include "optimizer_policy_tests.h"
#include "optimizer_quad_loop_tests.h"
