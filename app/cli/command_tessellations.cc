// `tessera tessellations`: the tessellations of Algorithm 1 for a parent volume and tolerance
// (docs/tessellations.md). Needs no project.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "app/jobs/box_options.h"
#include "core/tessellation/tessellation.h"
#include "core/util/error.h"

namespace tessera::cli {
using nlohmann::json;

TessellationOptions ParseTessellationOptions(const std::optional<std::string>& box_option,
                                             const std::optional<std::string>& theta_option) {
  TessellationOptions options;
  if (box_option) AssignBox(*box_option, options);
  if (theta_option) AssignTheta(*theta_option, options);
  return options;
}

namespace {

json TessellationsJson(const TessellationSet& set, bool with_voxels) {
  const TessellationOptions& o = set.options;
  json list = json::array();
  for (const Tessellation& t : set.tessellations) {
    json entry = {{"index", t.index},
                  {"size", t.size},
                  {"offset", t.offset},
                  {"voxels", t.voxel_count},
                  {"cells", t.cells},
                  {"protrusion",
                   {static_cast<double>(t.protrusion_um[0]) / 1e6,
                    static_cast<double>(t.protrusion_um[1]) / 1e6,
                    static_cast<double>(t.protrusion_um[2]) / 1e6}}};
    if (with_voxels) {
      json boxes = json::array();
      for (std::size_t i = t.first_voxel; i < t.first_voxel + t.voxel_count; ++i) {
        const Voxel& v = set.voxels[i];
        boxes.push_back({v.x0, v.y0, v.z0, v.x1, v.y1, v.z1});
      }
      entry["voxel_boxes"] = boxes;
    }
    list.push_back(entry);
  }
  return {{"box", {o.box_width, o.box_depth, o.box_height}},
          {"theta", o.theta},
          {"count", set.tessellations.size()},
          {"voxels", set.voxels.size()},
          {"tessellations", list}};
}

void PrintTessellations(const TessellationSet& set, bool with_voxels) {
  const TessellationOptions& o = set.options;
  std::printf("%zu tessellations, %zu voxels (B = %g x %g x %g m as W x D x H, theta = %g m)\n",
              set.tessellations.size(), set.voxels.size(), o.box_width, o.box_depth, o.box_height,
              o.theta);
  std::printf("%5s  %-22s %-8s %s\n", "index", "voxel w x d x h (m)", "copy", "voxels");
  for (const Tessellation& t : set.tessellations) {
    char size[64];
    std::snprintf(size, sizeof size, "%g x %g x %g", t.size[0], t.size[1], t.size[2]);
    std::printf("%5d  %-22s %-8s %zu\n", t.index, size, t.offset ? "offset" : "regular",
                t.voxel_count);
    if (!with_voxels) continue;
    for (std::size_t i = t.first_voxel; i < t.first_voxel + t.voxel_count; ++i) {
      const Voxel& v = set.voxels[i];
      std::printf("         %g,%g,%g,%g,%g,%g\n", v.x0, v.y0, v.z0, v.x1, v.y1, v.z1);
    }
  }
}

}  // namespace

void RegisterTessellations(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "tessellations", "the tessellations of the parent volume B (Algorithm 1) and their voxels");
  struct Args {
    std::optional<std::string> box, theta;
    bool list_voxels = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--box", args->box,
                  "parent volume W,D,H in metres: width along y, depth along x, height along z "
                  "(default 0.6,0.6,1.8)");
  cmd->add_option("--theta", args->theta, "protrusion tolerance in metres (default 0.1)");
  cmd->add_flag("--list-voxels", args->list_voxels,
                "also list each voxel's box x0,y0,z0,x1,y1,z1 (crop frame, metres)");
  cmd->add_flag("--json", context.json, "print the tessellations as JSON");
  cmd->callback([&context, args] {
    const TessellationSet set =
        GenerateTessellations(ParseTessellationOptions(args->box, args->theta));
    if (context.json) {
      PrintJson(TessellationsJson(set, args->list_voxels));
    } else {
      PrintTessellations(set, args->list_voxels);
    }
  });
}

}  // namespace tessera::cli
