#include "polydem/gradation/amount.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace polydem {
namespace {

std::string str(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

void check_density(double density) {
  if (!std::isfinite(density) || !(density > 0))
    throw std::invalid_argument("density " + str(density) + " kg/m^3: expected a positive density");
}

}  // namespace

SolidAmount amount_from_mass(double mass, double density) {
  check_density(density);
  if (!std::isfinite(mass) || !(mass > 0))
    throw std::invalid_argument("target mass " + str(mass) + " kg: expected a positive mass");
  SolidAmount a;
  a.solid_mass = mass;
  a.solid_volume = mass / density;
  std::ostringstream os;
  os << "solid mass " << mass << " kg (V_s = " << a.solid_volume << " m^3 at " << density << " kg/m^3)";
  a.summary = os.str();
  return a;
}

SolidAmount amount_from_box(const Vec3& box, double porosity, double density) {
  check_density(density);
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(box[i]) || !(box[i] > 0))
      throw std::invalid_argument("box side " + str(box[i]) + " m: expected positive box dimensions");
  if (!std::isfinite(porosity) || porosity < 0 || porosity >= 1)
    throw std::invalid_argument("porosity " + str(porosity) + ": expected a value in [0, 1)");
  SolidAmount a;
  a.box = box;
  a.porosity = porosity;
  const double v_box = box[0] * box[1] * box[2];
  a.solid_volume = v_box * (1 - porosity);
  a.solid_mass = a.solid_volume * density;
  std::ostringstream os;
  os << "box " << box[0] << " x " << box[1] << " x " << box[2] << " m (" << v_box << " m^3), porosity " << porosity
     << " (e = " << porosity / (1 - porosity) << "): V_s = " << a.solid_volume << " m^3, " << a.solid_mass << " kg";
  a.summary = os.str();
  return a;
}

double porosity_from_void_ratio(double e) {
  if (!std::isfinite(e) || e < 0) throw std::invalid_argument("void ratio " + str(e) + ": expected a value >= 0");
  return e / (1 + e);
}

Vec3 parse_box(const std::string& text) {
  Vec3 b;
  const char* p = text.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    b[i] = std::strtod(p, &end);
    if (end == p) throw std::invalid_argument("box '" + text + "': expected LxWxH in metres, e.g. 0.3x0.3x0.2");
    p = end;
    if (i < 2) {
      if (*p != 'x' && *p != 'X' && *p != '*')
        throw std::invalid_argument("box '" + text + "': expected LxWxH in metres, e.g. 0.3x0.3x0.2");
      ++p;
    }
  }
  if (*p != '\0') throw std::invalid_argument("box '" + text + "': expected LxWxH in metres, e.g. 0.3x0.3x0.2");
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(b[i]) || !(b[i] > 0))
      throw std::invalid_argument("box '" + text + "': side " + str(b[i]) + " m: expected positive dimensions");
  return b;
}

}  // namespace polydem
