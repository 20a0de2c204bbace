#include "report/stats_json.h"

namespace tinopt {

nlohmann::json to_json(const TinStats& s) {
  return {
      {"vertices", s.vertices},
      {"faces", s.faces},
      {"interior_edges", s.interior_edges},
      {"boundary_edges", s.boundary_edges},
      {"bbox", {{"xmin", s.min.x}, {"ymin", s.min.y}, {"xmax", s.max.x}, {"ymax", s.max.y}}},
      {"xy_area", s.xy_area},
      {"surface_area", s.surface_area},
      {"zmin", s.min.z},
      {"zmax", s.max.z},
  };
}

nlohmann::json to_json(const Validation& v) {
  return {
      {"ok", v.ok},
      {"problem_count", v.problem_count},
      {"problems", v.problems},
      {"boundary_loops", v.boundary_loops},
      {"components", v.components},
      {"unused_vertices", v.unused_vertices},
      {"euler", v.euler},
  };
}

nlohmann::json to_json(const MetreAreas& m) {
  return {{"xy_area", m.xy_area}, {"surface_area", m.surface_area}, {"method", m.method}};
}

nlohmann::json to_json(const EnergyTable& e) {
  return {{"Fc_g1", e.Fc_g1}, {"Fc", e.Fc}, {"Fa_g1", e.Fa_g1}, {"Fa", e.Fa}};
}

nlohmann::json to_json(const DihedralHistogram& h) {
  nlohmann::json bins = nlohmann::json::array();
  for (std::size_t k = 0; k < h.counts.size(); ++k)
    bins.push_back({{"from_deg", h.edges_deg[k]}, {"to_deg", h.edges_deg[k + 1]}, {"count", h.counts[k]}});
  return {{"interior_edges", h.interior_edges}, {"flat", h.flat}, {"max_deg", h.max_deg}, {"bins", bins}};
}

nlohmann::json to_json(const OptimizeReport& r) {
  nlohmann::json rejected;
  for (const auto& kind : kRejections.rows)
    if (kind.value != Rejection::None) rejected[kind.name] = r.rejected[static_cast<int>(kind.value)];
  nlohmann::json log = nlohmann::json::array();
  for (const LevelLog& l : r.log)
    log.push_back({{"level", l.level}, {"temperature", l.temperature}, {"attempts", l.attempts}, {"swaps", l.swaps},
                   {"energy", l.energy}});
  return {
      {"faces", r.faces},
      {"strategy", r.strategy},
      {"energy", r.energy},
      {"gamma", r.gamma},
      {"max_dihedral_deg", r.max_dihedral_deg},
      {"min_thickness", r.min_thickness},
      {"seed", r.seed},
      {"schedule", r.schedule},
      {"t0", r.t0},
      {"t0_factor", r.t0_factor},
      {"sweeps_per_level", r.sweeps_per_level},
      {"cooling", r.cooling},
      {"levels", r.levels},
      {"regions", r.regions},
      {"chains", r.chains},
      {"chain", r.chain},
      {"chain_F", r.chain_energy},
      {"greedy_candidate", r.greedy_candidate ? nlohmann::json{{"F", r.greedy_energy}, {"kept", r.greedy_kept}}
                                              : nlohmann::json(nullptr)},
      {"pilot", r.pilot.windows == 0 ? nlohmann::json(nullptr)
                                     : nlohmann::json{{"windows", r.pilot.windows},
                                                      {"triangles", r.pilot.triangles},
                                                      {"F_hot", r.pilot.energy_hot},
                                                      {"F_cold", r.pilot.energy_cold},
                                                      {"F_greedy", r.pilot.energy_greedy},
                                                      {"spread", r.pilot.spread},
                                                      {"F_spread_cold", r.pilot.energy_spread_cold},
                                                      {"F_spread_greedy", r.pilot.energy_spread_greedy},
                                                      {"start", to_string(r.pilot.start)},
                                                      {"seconds", r.pilot.seconds}}},
      {"max_levels_hit", r.max_levels_hit},
      {"restored_input", r.restored_input},
      {"attempts", r.attempts},
      {"swaps", r.swaps},
      {"rejected", rejected},
      {"seconds", r.seconds},
      {"stage_seconds", {{"setup", r.seconds_setup}, {"search", r.seconds_search}, {"finish", r.seconds_finish}}},
      {"F_before", r.energy_before},
      {"F_after", r.energy_after},
      {"energies", {{"before", to_json(r.before)}, {"after", to_json(r.after)}}},
      {"log", log},
  };
}

}  // namespace tinopt
