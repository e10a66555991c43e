#pragma once

#include "core/geometry/person_sample.h"
#include "io/db/project_database.h"

namespace tessera {

// What a stored detection says of where its person is in the frame (its silhouette decoded), for
// cutting the person out (export, the Studio's 3D view). A damaged silhouette is an InputError
// naming the detection.
PersonRegion RegionOf(const DetectionRow& detection);

}  // namespace tessera
