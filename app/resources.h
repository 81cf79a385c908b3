// Where the files gaitopt ships with (the MJCF model, the figure scripts) are found at run time.
#ifndef GAITOPT_APP_RESOURCES_H_
#define GAITOPT_APP_RESOURCES_H_

#include <string>

namespace gaitopt::cli {

// Path of `relative` (e.g. "models/point_mass_leg.xml", "scripts/figures.py") among gaitopt's data:
// under <prefix>/share/gaitopt when the program or the Python module running it was installed
// under <prefix> (`cmake --install`), else in the source tree it was built from.
std::string DataPath(const std::string& relative);

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_RESOURCES_H_
