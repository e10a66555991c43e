#pragma once

#include <string>

#include "app/jobs/job_options.h"
#include "core/tessellation/tessellation.h"

namespace tessera {

// The parent volume and protrusion tolerance of the tessellations (docs/tessellations.md), as
// `--box W,D,H` and `--theta T` of every job that tessellates; each throws InputError naming its
// option for a text that is not a plausible value.
void AssignBox(const std::string& text, TessellationOptions& box);
void AssignTheta(const std::string& text, TessellationOptions& box);
void DescribeBoxOptions(TessellationOptions& box, JobOptions& out);

}  // namespace tessera
