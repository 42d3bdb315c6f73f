// Small hands built in code for tests that must not depend on the mesh generator.
#ifndef HANDLOOP_TESTS_SIM_TEST_HANDS_H_
#define HANDLOOP_TESTS_SIM_TEST_HANDS_H_

#include <string>

#include "sim/hand_mesh.h"
#include "sim/hand_rig.h"

namespace handloop::sim::testing {

// A right hand of one box per bone (palm, phalanges, forearm), each box rigidly
// weighted to its bone's joint, in the canonical hand frame (fingers -y, palm facing
// -z, thumb +x), millimetres. Not watertight as a whole; every box is.
HandMesh MakeBoxHand();

// MakeBoxHand() rigged as a right hand, built once.
const HandRig& BoxRig();
// The mesh generator's default hand (HandShape()) of that side, rigged, built once.
const HandRig& DefaultRig(Side side = Side::kRight);

// A fresh directory under the test temp dir, removed first if it exists.
std::string FreshTempDir(const std::string& name);

}  // namespace handloop::sim::testing

#endif  // HANDLOOP_TESTS_SIM_TEST_HANDS_H_
