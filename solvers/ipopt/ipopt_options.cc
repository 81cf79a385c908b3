// IPOPT's options and return status: our settings and the user's on an IpoptApplication, and the
// names of its endings.
#include "solvers/ipopt/ipopt_options.h"

#include <cmath>
#include <cstdlib>

namespace gaitopt {

std::string SetOption(Ipopt::IpoptApplication& app, const std::string& name, const std::string& value,
                      bool apply) {
  const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = app.RegOptions()->GetOption(name);
  const std::string setting = name + "=" + value;
  if (!Ipopt::IsValid(option)) return setting + ": IPOPT has no option '" + name + "'";
  switch (option->Type()) {
    case Ipopt::OT_Number: {
      char* end = nullptr;
      const double number = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(number))
        return setting + ": " + name + " takes a number";
      if (!option->IsValidNumberSetting(number))
        return setting + ": outside the range IPOPT allows for " + name;
      if (apply) app.Options()->SetNumericValue(name, number);
      return "";
    }
    case Ipopt::OT_Integer: {
      char* end = nullptr;
      const long integer = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0') return setting + ": " + name + " takes an integer";
      if (!option->IsValidIntegerSetting(static_cast<Ipopt::Index>(integer)))
        return setting + ": outside the range IPOPT allows for " + name;
      if (apply) app.Options()->SetIntegerValue(name, static_cast<Ipopt::Index>(integer));
      return "";
    }
    case Ipopt::OT_String:
      if (!option->IsValidStringSetting(value))
        return setting + ": not one of the values IPOPT allows for " + name;
      if (apply) app.Options()->SetStringValue(name, value);
      return "";
    default: return "IPOPT option '" + name + "' has an unknown type";
  }
}

const char* ReturnStatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
    default: return "IPOPT: unknown return status";
  }
}

void SetOptions(Ipopt::IpoptApplication& app, const IpoptOptions& options) {
  app.Options()->SetIntegerValue("print_level", options.print_level);
  app.Options()->SetStringValue("sb", "yes");  // no banner
  app.Options()->SetNumericValue("obj_scaling_factor", options.obj_scaling_factor);
  app.Options()->SetStringValue("mu_strategy", "monotone");
  app.Options()->SetNumericValue("mu_init", options.warm_start ? options.warm_mu_init : options.mu_init);
  if (options.warm_start) {
    for (const char* push : {"bound_push", "bound_frac", "slack_bound_push", "slack_bound_frac"}) {
      app.Options()->SetNumericValue(push, options.warm_bound_push);
    }
  } else {
    app.Options()->SetNumericValue("bound_push", options.bound_push);
    app.Options()->SetNumericValue("bound_frac", options.bound_push);
  }
  // Unrelaxed bounds: relaxed, the leg reaches 1 + 5e-9 and C drops by ~1e-7 relative.
  app.Options()->SetNumericValue("bound_relax_factor", 0.0);
  app.Options()->SetNumericValue("tol", options.tol);
  app.Options()->SetNumericValue("constr_viol_tol", options.constr_viol_tol);
  app.Options()->SetIntegerValue("max_iter", options.max_iter);
  app.Options()->SetIntegerValue("mumps_mem_percent", options.mumps_mem_percent);
  for (const auto& [name, value] : options.extra) SetOption(app, name, value, true);
}

}  // namespace gaitopt
