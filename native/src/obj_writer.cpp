#include "facerig/obj_writer.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace facerig {
namespace fs = std::filesystem;
namespace {

// The material file `lib` (relative to `from`) copied for an OBJ in `to`,
// its image paths re-pointed: importers differ on whether an MTL's relative
// image paths start at the MTL's folder or the OBJ's, so the copy sits
// beside the OBJ and both readings find the images.
std::string copy_materials(const fs::path& lib, const fs::path& from, const fs::path& to, std::ostream& out) {
  std::ifstream in(from / lib);
  if (!in) return "";
  std::string line;
  while (std::getline(in, line)) {
    const size_t first = line.find_first_not_of(" \t");
    const bool image = first != std::string::npos &&
                       (line.compare(first, 4, "map_") == 0 || line.compare(first, 4, "bump") == 0 ||
                        line.compare(first, 4, "disp") == 0 || line.compare(first, 4, "norm") == 0);
    const size_t last = line.find_last_of(" \t");
    if (image && last != std::string::npos && last + 1 < line.size()) {
      const fs::path file(line.substr(last + 1));
      if (file.is_relative()) line = line.substr(0, last + 1) + fs::relative(from / file, to).generic_string();
    }
    out << line << '\n';
  }
  return (from / lib).string();
}

}  // namespace

void write_obj_with_positions(const std::string& source, const Points& positions, const std::string& target) {
  std::ifstream in(source);
  if (!in) throw InputError("cannot open '" + source + "'");
  std::ostringstream out;
  out << std::setprecision(9);
  const fs::path from = fs::absolute(fs::path(source)).parent_path();
  const fs::path to = fs::absolute(fs::path(target)).parent_path();
  std::ostringstream materials;
  const std::string mtl_name = fs::path(target).stem().string() + ".mtl";
  Eigen::Index next = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0 || line.rfind("v\t", 0) == 0) {
      if (next >= positions.rows())
        throw InputError("'" + source + "' has more vertices than the " + std::to_string(positions.rows()) + " given");
      // Keep what follows x y z (vertex colours).
      std::istringstream fields(line.substr(2));
      double x, y, z;
      fields >> x >> y >> z;
      std::string rest;
      std::getline(fields, rest);
      out << "v " << positions(next, 0) << ' ' << positions(next, 1) << ' ' << positions(next, 2) << rest << '\n';
      ++next;
    } else if (line.rfind("mtllib ", 0) == 0 && from != to) {
      if (copy_materials(fs::path(line.substr(7)), from, to, materials).empty())
        out << line << '\n';  // (a missing MTL stays as the source names it)
      else
        out << "mtllib " << mtl_name << '\n';
    } else {
      out << line << '\n';
    }
  }
  if (next != positions.rows())
    throw InputError("'" + source + "' has " + std::to_string(next) + " vertices, not the " +
                     std::to_string(positions.rows()) + " given");
  std::ofstream file(target);
  if (!file || !(file << out.str())) throw InputError("cannot write '" + target + "'");
  if (!materials.str().empty()) {
    const std::string mtl = (fs::path(target).parent_path() / mtl_name).string();
    std::ofstream m(mtl);
    if (!m || !(m << materials.str())) throw InputError("cannot write '" + mtl + "'");
  }
}

}  // namespace facerig
