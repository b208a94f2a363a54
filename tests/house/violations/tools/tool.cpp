// Fixture: tools may use scenes, gradation, io (and geometry, util), not contact (line 2).
#include "polydem/contact/broadphase.hpp"
#include "polydem/scenes/shear_run.hpp"
// Tools may start programs (not reported):
int launch() { return std::system("polygen generate"); }
