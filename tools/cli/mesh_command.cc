// handloop mesh: generate a procedural hand as glTF 2.0 binary.
#include <iostream>

#include "sim/hand_rig.h"
#include "sim/input_error.h"
#include "sim/mesh_generator.h"
#include "sim/rig_io.h"
#include "tools/cli/commands.h"

namespace handloop::cli {

Command AddMeshCommand(CLI::App& parent) {
  struct Options {
    std::string out;
    std::string side = "right";
    std::vector<std::string> shape;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "mesh", "Generate a procedural, watertight, skinned hand with a forearm stub (.glb)");
  app->add_option("--out", options->out, "Output file, glTF 2.0 binary (.glb)")->required();
  app->add_option("--side", options->side, "right or left")
      ->capture_default_str()
      ->check(CLI::IsMember({"left", "right"}));
  app->add_option("--shape", options->shape,
                  "Shape key KEY=VALUE (repeatable):\n" + sim::ShapeKeysHelp());
  return {app, [options] {
            sim::HandShape shape;
            for (const std::string& assignment : options->shape) {
              const size_t equals = assignment.find('=');
              if (equals == std::string::npos) {
                throw sim::InputError("--shape '" + assignment + "': expected KEY=VALUE");
              }
              sim::SetShapeKey(assignment.substr(0, equals), assignment.substr(equals + 1), &shape);
            }
            const sim::Side side = options->side == "left" ? sim::Side::kLeft : sim::Side::kRight;
            const sim::HandMesh mesh = sim::GenerateHandMesh(shape, side);
            sim::SaveHandMesh(mesh, side, options->out);
            std::cout << "wrote " << options->out << ": " << mesh.vertices.size() << " vertices, "
                      << mesh.triangles.size() << " triangles, hand length "
                      << sim::HandLength(mesh) << " mm\n";
            return kExitOk;
          }};
}

}  // namespace handloop::cli
