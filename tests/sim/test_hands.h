// Small hands built in code for tests that must not depend on the mesh generator.
#ifndef HANDLOOP_TESTS_SIM_TEST_HANDS_H_
#define HANDLOOP_TESTS_SIM_TEST_HANDS_H_

#include <string>

#include "sim/hand_mesh.h"

namespace handloop::sim::testing {

// A right hand of one box per bone (palm, phalanges, forearm), each box rigidly
// weighted to its bone's joint, in the canonical hand frame (fingers -y, palm facing
// -z, thumb +x), millimetres. Not watertight as a whole; every box is.
HandMesh MakeBoxHand();

// A fresh directory under the test temp dir, removed first if it exists.
std::string FreshTempDir(const std::string& name);

}  // namespace handloop::sim::testing

#endif  // HANDLOOP_TESTS_SIM_TEST_HANDS_H_
