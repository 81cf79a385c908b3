// Provenance recorded in every output file: the command, the options, library versions, the git revision.
#ifndef GAITOPT_APP_PROVENANCE_H_
#define GAITOPT_APP_PROVENANCE_H_

#include <nlohmann/json.hpp>
#include <string>

namespace gaitopt::cli {

// Versions of gaitopt and of every library it was built against or runs with.
nlohmann::json LibraryVersions();

// {"command", "options", "versions", "git_revision"} for an output file made by `command`.
nlohmann::json MakeProvenance(const std::string& command, nlohmann::json options);

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_PROVENANCE_H_
