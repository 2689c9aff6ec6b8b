#pragma once
// The contact sub-model table: every rolling and adhesion model of the contact law
// (contact_law.hpp), listed once. The lists below make the models' ids (the enums that
// PairParams holds), their case-file names (the reader's choices, io/case_materials.cpp), the
// parameter block of every adhesion law in PairParams (AdhesionParams), and the dispatch from a
// pair's ids to the law compiled for them: a switch, uniform per material pair, that picks a
// template instance (no virtual call, no function pointer in the per-contact path).
//
// An adhesion law is a struct in its own header (adhesion.hpp holds the two of the reference)
// with pure SG_HD inline functions on POD values, no allocation:
//   Params                          its parameters (distinct member names: they all sit in
//                                   PairParams, resolved at set-up, model/model.cpp)
//   update(params, in, history&)    the contact's history before this evaluation (a law with a
//                                   per-contact state; the others do nothing)
//   force(params, in, history)      the attraction (N, >= 0) at in.delta; 0 out of reach
//   potential(params, in, history)  its potential energy (J), for the energy ledger
//   stiffness(params, in, history)  dF_adh/d delta (N/m) at a touching contact; the servo walls
//                                   subtract it from the Hertz stiffness (wall/servo.cpp)
//   hysteretic_force(params, in, h) the part of force() that has no potential (a force that
//                                   depends on the contact's path): its work is booked as
//                                   dissipated (contact_law.hpp: ContactResult::power); 0 for a
//                                   conservative law
//   coarse_grain(params&, k, stress) the real bead's stated forces scaled, term by term, to
//                                   beads k times larger under the bond (false: F ~ k^3) or
//                                   the stress rule (true: F ~ k^2) (model/model.cpp)
// with `in` the contact's AdhesionInput (adhesion.hpp). Adding a law: its header, its row in
// SG_ADHESION_LAWS, and its keys in the case-file reader (io/case_materials.cpp).
#include "sandglass/contact/adhesion.hpp"
#include "sandglass/contact/history.hpp"
#include "sandglass/core/hd.hpp"

// X(id, Law): id is the model's case-file name (interactions[].adhesion.model) and its
// AdhesionModel enumerator, Law its struct. `none` comes first and is no law.
#define SG_ADHESION_LAWS(X)                \
  X(constant, ConstantAdhesion)            \
  X(linear_gravity, LinearGravityAdhesion) \
  X(overlap_history, OverlapHistoryAdhesion)

// X(id): the rolling models after `none` (contact/rolling.hpp; evaluated in contact_law.hpp).
#define SG_ROLLING_MODELS(X) \
  X(type_a)                  \
  X(type_c)

namespace sg::contact {

#define SG_ENUMERATOR(id, ...) id,
enum class AdhesionModel : int { none = 0, SG_ADHESION_LAWS(SG_ENUMERATOR) };
enum class RollingModel : int { none = 0, SG_ROLLING_MODELS(SG_ENUMERATOR) };
#undef SG_ENUMERATOR

// A model's case-file name and id (the reader's table of choices).
template <class Id>
struct ModelName {
  const char* name;
  Id id;
};
#define SG_NAME_ROW(id, ...) {#id, AdhesionModel::id},
inline constexpr ModelName<AdhesionModel> kAdhesionNames[] = {{"none", AdhesionModel::none},
                                                              SG_ADHESION_LAWS(SG_NAME_ROW)};
#undef SG_NAME_ROW
#define SG_NAME_ROW(id) {#id, RollingModel::id},
inline constexpr ModelName<RollingModel> kRollingNames[] = {{"none", RollingModel::none},
                                                            SG_ROLLING_MODELS(SG_NAME_ROW)};
#undef SG_NAME_ROW

// `none`: no attraction.
struct NoAdhesion {
  struct Params {};
  SG_FORCE_INLINE SG_HD static void update(const Params&, const AdhesionInput&, ContactHistory&) {}
  SG_FORCE_INLINE SG_HD static double force(const Params&, const AdhesionInput&,
                                            const ContactHistory&) {
    return 0.0;
  }
  SG_HD static double potential(const Params&, const AdhesionInput&, const ContactHistory&) {
    return 0.0;
  }
  SG_HD static double stiffness(const Params&, const AdhesionInput&, const ContactHistory&) {
    return 0.0;
  }
  SG_FORCE_INLINE SG_HD static double hysteretic_force(const Params&, const AdhesionInput&,
                                                       const ContactHistory&) {
    return 0.0;
  }
  SG_HD static void coarse_grain(Params&, double, bool) {}
};

// The law of an id: AdhesionLaw<AdhesionModel::constant> is ConstantAdhesion.
template <AdhesionModel A>
struct AdhesionLawOf {
  using type = NoAdhesion;
};
#define SG_LAW_OF(id, Law)                  \
  template <>                               \
  struct AdhesionLawOf<AdhesionModel::id> { \
    using type = Law;                       \
  };
SG_ADHESION_LAWS(SG_LAW_OF)
#undef SG_LAW_OF
template <AdhesionModel A>
using AdhesionLaw = typename AdhesionLawOf<A>::type;

// Every adhesion law's parameters, side by side (PairParams and InteractionDef hold one).
template <class... Laws>
struct ParamsOf : Laws::Params... {};
#define SG_LAW_TYPE(id, Law) Law,
struct AdhesionParams : ParamsOf<SG_ADHESION_LAWS(SG_LAW_TYPE) NoAdhesion> {};
#undef SG_LAW_TYPE

// Calls f.template operator()<A>() for model a.
template <class F>
SG_HD inline decltype(auto) with_adhesion(AdhesionModel a, F&& f) {
  switch (a) {
#define SG_CASE(id, ...)  \
  case AdhesionModel::id: \
    return f.template operator()<AdhesionModel::id>();
    SG_ADHESION_LAWS(SG_CASE)
#undef SG_CASE
    case AdhesionModel::none:
      break;
  }
  return f.template operator()<AdhesionModel::none>();
}

// Calls f.template operator()<R>() for model r.
template <class F>
SG_HD inline decltype(auto) with_rolling(RollingModel r, F&& f) {
  switch (r) {
#define SG_CASE(id)      \
  case RollingModel::id: \
    return f.template operator()<RollingModel::id>();
    SG_ROLLING_MODELS(SG_CASE)
#undef SG_CASE
    case RollingModel::none:
      break;
  }
  return f.template operator()<RollingModel::none>();
}

// Calls f.template operator()<A>() for every adhesion model, `none` first (tests).
template <class F>
void for_each_adhesion_model(F&& f) {
  for (const auto& row : kAdhesionNames) with_adhesion(row.id, f);
}

// The law of model a, called at run time (the servo walls, the energy ledger, set-up).
SG_HD inline double adhesion_force(AdhesionModel a, const AdhesionParams& p,
                                   const AdhesionInput& in, const ContactHistory& h) {
  return with_adhesion(a, [&]<AdhesionModel A>() { return AdhesionLaw<A>::force(p, in, h); });
}
SG_HD inline double adhesion_potential(AdhesionModel a, const AdhesionParams& p,
                                       const AdhesionInput& in, const ContactHistory& h) {
  return with_adhesion(a, [&]<AdhesionModel A>() { return AdhesionLaw<A>::potential(p, in, h); });
}
SG_HD inline double adhesion_stiffness(AdhesionModel a, const AdhesionParams& p,
                                       const AdhesionInput& in, const ContactHistory& h) {
  return with_adhesion(a, [&]<AdhesionModel A>() { return AdhesionLaw<A>::stiffness(p, in, h); });
}
// Every law's stated (real-bead) forces scaled to beads k times larger under the rule.
SG_HD inline void coarse_grain_adhesion(AdhesionParams& p, double k, bool stress_rule) {
#define SG_SCALE(id, Law) Law::coarse_grain(p, k, stress_rule);
  SG_ADHESION_LAWS(SG_SCALE)
#undef SG_SCALE
}

}  // namespace sg::contact
