// The model the replay assumes (docs/mujoco.md, "The model"), checked once when it is loaded.
#include "sim/layout.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace gaitopt::sim {
namespace {

[[noreturn]] void Refuse(const std::string& what) {
  throw std::runtime_error(what);
}

int Id(const mjModel* m, mjtObj type, const char* name, const char* what) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) Refuse(std::string("model has no ") + what + " named '" + name + "'");
  return id;
}

// The shortest decimal that reads back as v (9.81, not 9.8100000000000005; 1.000000000001, not 1).
std::string Number(double v) {
  char text[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

bool IsZero3(const mjtNum* v) {
  return v[0] == 0 && v[1] == 0 && v[2] == 0;
}

// The mass: one body of mass 1 at the world's origin, unrotated, whose two slide joints along x
// and z are the only degrees of freedom, with no stiffness, damping or armature: then qpos is the
// mass's world position and eq. (1) has m = 1.
void CheckMass(const mjModel* m) {
  const int jx = Id(m, mjOBJ_JOINT, "x", "joint"), jy = Id(m, mjOBJ_JOINT, "y", "joint");
  const int mass = Id(m, mjOBJ_BODY, "mass", "body");
  if (m->nq != 2 || m->nv != 2)
    Refuse("model must have exactly the slide joints 'x' and 'y' (it has " + std::to_string(m->nv) +
           " dofs)");
  const struct {
    int id;
    const char* name;
    mjtNum axis[3];
  } joints[] = {{jx, "x", {1, 0, 0}}, {jy, "y", {0, 0, 1}}};
  for (const auto& j : joints) {
    const std::string joint = std::string("joint '") + j.name + "'";
    if (m->jnt_type[j.id] != mjJNT_SLIDE) Refuse(joint + " must be a slide joint");
    if (m->jnt_bodyid[j.id] != mass) Refuse(joint + " must move body 'mass'");
    const mjtNum* a = m->jnt_axis + 3 * j.id;
    if (a[0] != j.axis[0] || a[1] != j.axis[1] || a[2] != j.axis[2])
      Refuse(joint + " must slide along (" + Number(j.axis[0]) + ", 0, " + Number(j.axis[2]) + ")");
    const int dof = m->jnt_dofadr[j.id];
    if (m->jnt_stiffness[j.id] != 0 || m->dof_damping[dof] != 0 || m->dof_armature[dof] != 0)
      Refuse(joint + " must have no stiffness, damping or armature");
  }
  if (m->body_mass[mass] != 1)
    Refuse("body 'mass' has mass " + Number(m->body_mass[mass]) +
           "; the replay assumes 1 (units m = g = l_max = 1)");
  if (m->body_parentid[mass] != 0 || !IsZero3(m->body_pos + 3 * mass) || m->body_quat[4 * mass] != 1)
    Refuse("body 'mass' must be a child of the world at its origin, unrotated");
  const int foot = Id(m, mjOBJ_BODY, "foot", "body");
  if (m->body_mocapid[foot] < 0) Refuse("model body 'foot' is not a mocap body");
}

// The leg: the spatial tendon 'leg' through exactly the site 'foot' on the foot's body origin and
// the site 'hip' on the mass's, so that its length is the leg length l and its velocity l'.
void CheckLeg(const mjModel* m) {
  const int leg = Id(m, mjOBJ_TENDON, "leg", "tendon");
  const int foot = Id(m, mjOBJ_SITE, "foot", "site"), hip = Id(m, mjOBJ_SITE, "hip", "site");
  if (m->site_bodyid[foot] != Id(m, mjOBJ_BODY, "foot", "body") || !IsZero3(m->site_pos + 3 * foot))
    Refuse("site 'foot' must be at the origin of body 'foot'");
  if (m->site_bodyid[hip] != Id(m, mjOBJ_BODY, "mass", "body") || !IsZero3(m->site_pos + 3 * hip))
    Refuse("site 'hip' must be at the origin of body 'mass'");
  const int adr = m->tendon_adr[leg];
  const bool sites =
      m->tendon_num[leg] == 2 && m->wrap_type[adr] == mjWRAP_SITE && m->wrap_type[adr + 1] == mjWRAP_SITE;
  const bool ends = sites && ((m->wrap_objid[adr] == foot && m->wrap_objid[adr + 1] == hip) ||
                              (m->wrap_objid[adr] == hip && m->wrap_objid[adr + 1] == foot));
  if (!ends) Refuse("tendon 'leg' must run from site 'foot' to site 'hip' and through nothing else");
}

// One actuator on the tendon 'leg' with gear 1, a fixed gain and no bias, unlimited.
void CheckOnLeg(const mjModel* m, int id, const char* name, double gain) {
  const std::string actuator = std::string("actuator '") + name + "'";
  if (m->actuator_trntype[id] != mjTRN_TENDON ||
      m->actuator_trnid[2 * id] != mj_name2id(m, mjOBJ_TENDON, "leg"))
    Refuse(actuator + " must act on tendon 'leg'");
  if (m->actuator_gear[6 * id] != 1) Refuse(actuator + " must have gear 1");
  if (m->actuator_gaintype[id] != mjGAIN_FIXED || m->actuator_gainprm[mjNGAIN * id] != gain)
    Refuse(actuator + " must have a fixed gain of " + Number(gain));
  if (m->actuator_biastype[id] != mjBIAS_NONE) Refuse(actuator + " must have no bias");
  if (m->actuator_ctrllimited[id] || m->actuator_forcelimited[id] || m->actuator_actlimited[id])
    Refuse(actuator + " must not limit its control, force or activation");
}

// The actuators: 'leg' first, act = F (an integrator of ctrl = F', gain 1); 'leg_work', act = the
// net work (dyntype user, integrated from mjcb_act_dyn; gain 0, so it pushes nothing); no others.
void CheckActuators(const mjModel* m) {
  if (Id(m, mjOBJ_ACTUATOR, "leg", "actuator") != 0) Refuse("actuator 'leg' must be the first");
  if (m->actuator_dyntype[0] != mjDYN_INTEGRATOR) Refuse("actuator 'leg' must be an integrator");
  if (m->na != m->nu) Refuse("every actuator must have dynamics (an activation)");
  const int work = Id(m, mjOBJ_ACTUATOR, "leg_work", "actuator");
  if (m->actuator_dyntype[work] != mjDYN_USER) Refuse("actuator 'leg_work' must have dyntype 'user'");
  if (m->nu != 2) Refuse("model must have only the actuators 'leg' and 'leg_work'");
  CheckOnLeg(m, 0, "leg", 1);
  CheckOnLeg(m, work, "leg_work", 0);
}

// Gravity (0, 0, -1) for g = 1, applied; no medium; RK4 (the replay's step and sub-step rules).
void CheckOptions(const mjModel* m) {
  const mjtNum* g = m->opt.gravity;
  if (g[0] != 0 || g[1] != 0 || g[2] != -1)
    Refuse("model gravity is (" + Number(g[0]) + ", " + Number(g[1]) + ", " + Number(g[2]) +
           "); it must be (0, 0, -1) for the units m = g = l_max = 1");
  if (m->opt.disableflags & (mjDSBL_GRAVITY | mjDSBL_ACTUATION))
    Refuse("model must not disable gravity or actuation");
  if (m->opt.density != 0 || m->opt.viscosity != 0 || !IsZero3(m->opt.wind))
    Refuse("model must have no medium (density, viscosity and wind 0)");
  if (m->opt.integrator != mjINT_RK4) Refuse("model integrator must be RK4");
}

}  // namespace

void CheckModel(const mjModel* m) {
  CheckMass(m);
  CheckLeg(m);
  CheckActuators(m);
  CheckOptions(m);
}

Layout LayoutOf(const mjModel* m) {
  Layout l;
  const int jx = mj_name2id(m, mjOBJ_JOINT, "x"), jy = mj_name2id(m, mjOBJ_JOINT, "y");
  l.qx = m->jnt_qposadr[jx];
  l.qy = m->jnt_qposadr[jy];
  l.vx = m->jnt_dofadr[jx];
  l.vy = m->jnt_dofadr[jy];
  l.mocap = m->body_mocapid[mj_name2id(m, mjOBJ_BODY, "foot")];
  l.force = ActAddress(m, 0);
  l.work = ActAddress(m, mj_name2id(m, mjOBJ_ACTUATOR, "leg_work"));
  return l;
}

}  // namespace gaitopt::sim
