// Private: IPOPT's options as we set them, the user's checked by IPOPT's own registry, and its
// return status by name.
#ifndef GAITOPT_SOLVERS_IPOPT_IPOPT_OPTIONS_H_
#define GAITOPT_SOLVERS_IPOPT_IPOPT_OPTIONS_H_

#include <IpIpoptApplication.hpp>
#include <string>

#include "solvers/ipopt/ipopt_solver.h"

namespace gaitopt {

// Checks `value` against IPOPT's registered option `name` and, if `apply`, sets it on `app`. Empty
// if valid, else the reason. IPOPT's own setters print their complaints; this says them in one line.
std::string SetOption(Ipopt::IpoptApplication& app, const std::string& name, const std::string& value,
                      bool apply);

// Our settings (docs/transcription.md, "The second solver"), then the user's over them.
void SetOptions(Ipopt::IpoptApplication& app, const IpoptOptions& options);

// IPOPT's ApplicationReturnStatus by its enumerator's name.
const char* ReturnStatusName(Ipopt::ApplicationReturnStatus status);

}  // namespace gaitopt

#endif  // GAITOPT_SOLVERS_IPOPT_IPOPT_OPTIONS_H_
