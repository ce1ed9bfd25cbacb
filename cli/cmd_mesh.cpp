// `tpps mesh SCENE.json -o OUT.stl|.obj|.ply|.glb`: the solids' boundary as a triangle mesh.
#include <cstdio>
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/scene_set.h"
#include "renderer/core/error.h"
#include "renderer/scene/json_text.h"
#include "renderer/mesh/mesh_export.h"

namespace tpps::cli {

static void register_mesh(CLI::App& app, int& exit_code) {
  struct Args {
    std::string scene, output, format;
    std::vector<std::string> sets;
    double tolerance = 0.0;
    bool stats = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "mesh",
      "Write the solids' boundary as a watertight, outward-oriented triangle mesh (CPU, double).\n"
      "The scene may carry \"mesh\": {\"tolerance\": t, \"format\": \"stl|obj|ply|glb\"}.\n"
      "  tpps mesh examples/cylinder-sector.json -o sector.stl");
  cmd->add_option("scene", args->scene, "scene JSON file, or - for stdin")->required();
  cmd->add_option("-o,--output", args->output, "output file (.stl, .obj, .ply, .glb), or - for stdout")->required();
  cmd->add_option("--tolerance", args->tolerance, "chord tolerance in scene units (default 1e-4 of the diameter)");
  cmd->add_option("--format", args->format, "stl|obj|ply|glb (default: from the output's extension, else stl)");
  add_set_option(*cmd, args->sets);
  cmd->add_flag("--stats", args->stats, "print vertex/triangle counts and the volume on stderr");
  cmd->callback([args, &exit_code] {
    exit_code = guarded("mesh", [&] {
      MeshOptions options;
      const std::vector<SceneSet> sets = parse_sets(args->sets);
      nlohmann::json request = parse_json_text(read_input(args->scene));
      apply_sets(request, sets);
      Scene scene = parse_mesh_request(request, options);
      if (args->tolerance != 0.0) {
        if (!(args->tolerance > 0.0)) throw UserError("--tolerance", "expected a number > 0");
        options.tolerance = args->tolerance;
      }
      if (!args->format.empty()) {
        options.format = parse_mesh_format(args->format, "--format");
      } else if (!options.has_format) {
        const auto dot = args->output.rfind('.');
        std::string ext = dot == std::string::npos ? "" : args->output.substr(dot + 1);
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (ext == "stl" || ext == "obj" || ext == "ply" || ext == "glb") options.format = parse_mesh_format(ext, "--output");
        else if (args->output != "-")
          throw UserError("--output", "cannot tell the format from '" + args->output +
                                          "' (use .stl, .obj, .ply or .glb, or --format)");
      }
      const Mesh mesh = mesh_scene(scene, options);
      const std::string bytes = encode_mesh(mesh, options.format);
      if (args->output == "-") {
        write_stdout(std::vector<unsigned char>(bytes.begin(), bytes.end()));
      } else {
        write_file_atomic(args->output, std::vector<unsigned char>(bytes.begin(), bytes.end()));
      }
      if (args->stats)
        std::fprintf(stderr, "vertices %zu triangles %zu volume %.17g\n", mesh.vertices.size(),
                     mesh.triangles.size(), mesh_volume(mesh));
      return kExitOk;
    });
  });
}

TPPS_REGISTER_COMMAND(25, register_mesh);

}  // namespace tpps::cli
