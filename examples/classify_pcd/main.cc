// classify_pcd MODEL.json CLOUD.pcd: classifies one person crop (a PCD file in Tessera's crop
// frame: x along the line of sight, y left, z up, feet at z = 0, the person's axis at x = y = 0)
// with a Tessera model file, and prints the score and the label.
//
// Errors are one line, "classify_pcd: error: <file>: <what is wrong>", exit status 2.

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/classifier/classifier.h"

namespace {

// What a user can fix: a missing or damaged file.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the file");
  return text.str();
}

tessera::AttributeModel LoadModel(const std::string& path) {
  try {
    return tessera::ModelFromJson(ReadText(path));
  } catch (const std::invalid_argument& e) {
    throw InputError(path + ": " + e.what());
  }
}

bool HasField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (const auto& field : blob.fields) {
    if (field.name == name) return true;
  }
  return false;
}

// Tessera's PointCloud is a struct of arrays, colours in R, G, B order (PCL stores B, G, R).
tessera::PointCloud LoadCloud(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": no such file");
  // The header first, checked: PCL 1.13 accepts any text as a header with no fields, and its
  // read() then crashes.
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, type = 0;
  unsigned int data_start = 0;
  if (reader.readHeader(path, blob, origin, orientation, version, type, data_start) != 0 ||
      blob.fields.empty()) {
    throw InputError(path + ": not a PCD file");
  }
  if (!HasField(blob, "x") || !HasField(blob, "y") || !HasField(blob, "z")) {
    throw InputError(path + ": the cloud has no x, y, z fields");
  }
  if (reader.read(path, blob) != 0) throw InputError(path + ": not a readable PCD file");
  const bool colour = HasField(blob, "rgb") || HasField(blob, "rgba");
  pcl::PointCloud<pcl::PointXYZRGB> points;
  pcl::fromPCLPointCloud2(blob, points);
  tessera::PointCloud cloud;
  cloud.width = static_cast<int>(points.width);
  cloud.height = static_cast<int>(points.height);
  for (const pcl::PointXYZRGB& p : points) {
    cloud.xyz.insert(cloud.xyz.end(), {p.x, p.y, p.z});
    if (colour) cloud.rgb.insert(cloud.rgb.end(), {p.r, p.g, p.b});
  }
  return cloud;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: classify_pcd MODEL.json CLOUD.pcd\n";
    return 2;
  }
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // errors come as one line below
  try {
    const tessera::AttributeModel model = LoadModel(argv[1]);
    const tessera::PointCloud cloud = LoadCloud(argv[2]);
    tessera::Classifier classifier(model);
    const tessera::Classification c = classifier.Classify(cloud);
    std::printf("%s: score %.17g, label %d (%s)\n", model.attribute.c_str(), c.score, c.label,
                c.label == 1 ? "yes" : "no");
    return 0;
  } catch (const InputError& e) {
    std::cerr << "classify_pcd: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "classify_pcd: internal error: " << e.what() << "\n";
    return 1;
  }
}
