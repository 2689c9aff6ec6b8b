// Case file sections: materials and interactions.
#include <cmath>

#include "sandglass/io/case_sections.hpp"

namespace sg::caseio {

int material_index(const Reader& rd, const Model& m, const YAML::Node& at, const std::string& key,
                   const std::string& name) {
  for (int k = 0; k < m.n_materials(); ++k)
    if (m.materials[k].name == name) return k;
  std::string list;
  for (const Material& mat : m.materials) list += (list.empty() ? "" : ", ") + mat.name;
  rd.fail(at, key, "unknown material '" + name + "' (defined: " + list + ")");
}

void read_materials(const Reader& rd, const YAML::Node& root, Model& model) {
  const YAML::Node mats = root["materials"];
  if (!mats.IsDefined()) rd.fail(root, "materials", "missing required key");
  rd.check_unique(mats, "materials");
  for (const auto& kv : mats) {
    const std::string name = kv.first.Scalar();
    const std::string path = "materials." + name;
    const YAML::Node m = kv.second;
    rd.check_keys(m, path, {"density", "youngs_modulus", "poisson_ratio"});
    Material mat;
    mat.name = name;
    mat.density = rd.number(m, path, "density", Dim::density);
    mat.youngs_modulus = rd.number(m, path, "youngs_modulus", Dim::pressure);
    mat.poisson_ratio = rd.number(m, path, "poisson_ratio", Dim::none);
    require(rd, mat.density > 0.0, m["density"], path + ".density", "must be > 0");
    require(rd, mat.youngs_modulus > 0.0, m["youngs_modulus"], path + ".youngs_modulus",
            "must be > 0");
    require(rd, mat.poisson_ratio >= 0.0 && mat.poisson_ratio < 0.5, m["poisson_ratio"],
            path + ".poisson_ratio", "must be in [0, 0.5)");
    model.materials.push_back(mat);
  }
  if (model.materials.empty()) rd.fail(mats, "materials", "define at least one material");
}

std::vector<InteractionDef> read_interactions(const Reader& rd, const YAML::Node& root,
                                              const Model& model, std::vector<YAML::Node>& nodes) {
  std::vector<InteractionDef> out;
  const YAML::Node list = root["interactions"];
  if (!list.IsDefined()) rd.fail(root, "interactions", "missing required key");
  rd.expect_seq(list, "interactions");
  for (size_t k = 0; k < list.size(); ++k) {
    const YAML::Node it = list[k];
    const std::string path = "interactions[" + std::to_string(k) + "]";
    rd.check_keys(
        it, path,
        {"materials", "restitution", "static_friction", "dynamic_friction", "rolling", "adhesion"});
    InteractionDef d;
    const YAML::Node pair = it["materials"];
    if (!is_seq(pair) || pair.size() != 2 || !is_scalar(pair[0]) || !is_scalar(pair[1]))
      rd.fail(pair.IsDefined() ? pair : it, path + ".materials",
              "expected a list of two material names");
    d.material_a = material_index(rd, model, pair[0], path + ".materials", pair[0].Scalar());
    d.material_b = material_index(rd, model, pair[1], path + ".materials", pair[1].Scalar());
    d.restitution = rd.number(it, path, "restitution", Dim::none);
    require(rd, d.restitution > 0.0 && d.restitution <= 1.0, it["restitution"],
            path + ".restitution", "must be in (0, 1]");
    d.static_friction = rd.number_or(it, path, "static_friction", Dim::none, 0.0);
    d.dynamic_friction = rd.number_or(it, path, "dynamic_friction", Dim::none, d.static_friction);
    require(rd, d.static_friction >= 0.0, it["static_friction"], path + ".static_friction",
            "must be >= 0");
    require(rd, d.dynamic_friction >= 0.0, it["dynamic_friction"], path + ".dynamic_friction",
            "must be >= 0");
    require(rd, d.dynamic_friction <= d.static_friction, it["dynamic_friction"],
            path + ".dynamic_friction",
            "must not exceed static_friction (" + fmt_num(d.static_friction) + ")");
    if (const YAML::Node r = it["rolling"]; r.IsDefined()) {
      const std::string rp = path + ".rolling";
      rd.check_keys(r, rp, {"model", "coefficient", "damping"});
      d.rolling = rd.choice(r, rp, "model", "rolling model", contact::kRollingNames);
      if (d.rolling == contact::RollingModel::none && r.size() > 1)
        rd.fail(r, rp, "model none takes no other keys");
      if (d.rolling != contact::RollingModel::none) {
        d.rolling_coefficient = rd.number(r, rp, "coefficient", Dim::none);
        require(rd, d.rolling_coefficient >= 0.0, r["coefficient"], rp + ".coefficient",
                "must be >= 0");
      }
      d.rolling_damping = rd.number_or(r, rp, "damping", Dim::none, 0.3);
      require(rd, d.rolling_damping >= 0.0 && d.rolling_damping <= 1.0, r["damping"],
              rp + ".damping", "must be in [0, 1]");
    }
    if (const YAML::Node a = it["adhesion"]; a.IsDefined()) {
      const std::string ap = path + ".adhesion";
      rd.check_keys(a, ap,
                    {"model", "fraction", "distance", "gravity", "a", "b", "reference_mass",
                     "coefficient", "exponent", "coarse_grain", "coarse_grain_rule"});
      // the laws of the table (contact/laws.hpp); each law's keys below
      d.adhesion = rd.choice(a, ap, "model", "adhesion model", contact::kAdhesionNames);
      if (d.adhesion == contact::AdhesionModel::none && a.size() > 1)
        rd.fail(a, ap, "model none takes no other keys");
      if (d.adhesion == contact::AdhesionModel::linear_gravity) {
        // F = a G + b (N), G the local gravity in g0 (docs/case-format.md)
        for (const char* key : {"fraction", "gravity"})
          if (a[key].IsDefined())
            rd.fail(a[key], ap + "." + key,
                    "not a key of model linear_gravity (a, b, distance, reference_mass)");
        contact::LinearGravityAdhesion::Params& q = d.adhesion_params;
        q.a_adh = rd.number(a, ap, "a", Dim::force);
        q.b_adh = rd.number_or(a, ap, "b", Dim::force, 0.0);
        q.m_ref_adh = rd.number_or(a, ap, "reference_mass", Dim::mass, 0.0);
        require(rd, q.m_ref_adh >= 0.0, a["reference_mass"], ap + ".reference_mass",
                "must be >= 0");
        d.adhesion_distance = rd.number_or(a, ap, "distance", Dim::length, 1.0e-8);
        require(rd, d.adhesion_distance >= 0.0, a["distance"], ap + ".distance", "must be >= 0");
      } else {
        for (const char* key : {"a", "b", "reference_mass"})
          if (a[key].IsDefined())
            rd.fail(a[key], ap + "." + key, "only model linear_gravity takes this key");
      }
      const bool history = d.adhesion == contact::AdhesionModel::overlap_history;
      if (!history)
        for (const char* key : {"coefficient", "exponent"})
          if (a[key].IsDefined())
            rd.fail(a[key], ap + "." + key, "only model overlap_history takes this key");
      if (d.adhesion == contact::AdhesionModel::constant || history) {
        // the constant law's term: f_adh g min(m_i, m_j)
        double& f = history ? d.adhesion_params.f_hist : d.adhesion_params.f_adh;
        f = history ? rd.number_or(a, ap, "fraction", Dim::none, 0.0)
                    : rd.number(a, ap, "fraction", Dim::none);
        require(rd, f >= 0.0, a["fraction"], ap + ".fraction", "must be >= 0");
        if (history) {
          // the memory term: kappa E* R*^(2-p) delta_max^p
          contact::OverlapHistoryAdhesion::Params& q = d.adhesion_params;
          q.kappa_hist = rd.number(a, ap, "coefficient", Dim::none);
          require(rd, std::isfinite(q.kappa_hist) && q.kappa_hist >= 0.0, a["coefficient"],
                  ap + ".coefficient", "must be >= 0");
          q.p_hist = rd.number_or(a, ap, "exponent", Dim::none, 1.0);
          require(rd, std::isfinite(q.p_hist) && q.p_hist > 0.0 && q.p_hist <= 3.0, a["exponent"],
                  ap + ".exponent", "must be in (0, 3]");
        }
        d.adhesion_distance = rd.number_or(a, ap, "distance", Dim::length, 1.0e-8);
        require(rd, d.adhesion_distance >= 0.0, a["distance"], ap + ".distance", "must be >= 0");
        const std::string g = a["gravity"].IsDefined() ? rd.text(a, ap, "gravity") : "case";
        if (g == "earth")
          d.adhesion_gravity_earth = true;
        else if (g != "case")
          rd.fail(a["gravity"], ap + ".gravity", "must be 'case' or 'earth', got '" + g + "'");
      }
      if (d.adhesion != contact::AdhesionModel::none) {
        // the block states the real bead's adhesion; beads coarse_grain times larger get it
        // scaled by the rule (each law's coarse_grain, contact/adhesion.hpp)
        d.adhesion_coarse_grain = rd.number_or(a, ap, "coarse_grain", Dim::none, 1.0);
        require(rd,
                std::isfinite(d.adhesion_coarse_grain) && d.adhesion_coarse_grain >= 1.0 &&
                    d.adhesion_coarse_grain <= 100.0,
                a["coarse_grain"], ap + ".coarse_grain", "must be in [1, 100]");
        if (a["coarse_grain_rule"].IsDefined())
          d.adhesion_stress_rule = rd.choice<bool>(a, ap, "coarse_grain_rule", "coarse-grain rule",
                                                   {{"bond", false}, {"stress", true}});
      }
    }
    for (size_t q = 0; q < out.size(); ++q) {
      const bool same = (out[q].material_a == d.material_a && out[q].material_b == d.material_b) ||
                        (out[q].material_a == d.material_b && out[q].material_b == d.material_a);
      if (same)
        rd.fail(pair, path + ".materials",
                "pair already defined by interactions[" + std::to_string(q) + "]");
    }
    out.push_back(d);
    nodes.push_back(it);
  }
  return out;
}

}  // namespace sg::caseio
