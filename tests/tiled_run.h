// Tiled runs in tests: plan, every tile, merge, and a TIN's triangles as a set to compare TINs by.
#pragma once
#include <array>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/tin.h"
#include "pipeline/run_pipeline.h"
#include "pipeline/tiles.h"

namespace tinopt::test {

struct Tiled {
  TileJob job;
  tinopt::RunResult merged;
};

// plan, every tile (in `order`, or 0..N-1), merge.
inline Tiled tiled_run(const RunOptions& o, const std::string& job_dir, const std::string& outdir, double tile,
                       const std::vector<int>& order = {}) {
  TilePlanOptions p;
  p.run = o;
  p.job_dir = job_dir;
  p.tile_size = tile;
  Tiled t;
  t.job = plan_tiles(p);
  std::vector<int> ids = order;
  if (ids.empty())
    for (const TileInfo& info : t.job.tiles) ids.push_back(info.id);
  for (int id : ids) run_tile(t.job, id, o);
  RunOptions m = o;
  m.outdir = outdir;
  t.merged = merge_tiles(read_tile_job(job_dir), m);
  return t;
}

// Triangles by their corners' coordinates, each rotated to start at its smallest corner.
inline std::multiset<std::array<double, 6>> triangle_set(const Tin& tin) {
  std::multiset<std::array<double, 6>> s;
  for (const Triangle& t : tin.triangles) {
    int k = 0;
    for (int i = 1; i < 3; ++i) {
      const Vec3 &a = tin.vertices[t[i]], &b = tin.vertices[t[k]];
      if (std::pair{a.x, a.y} < std::pair{b.x, b.y}) k = i;
    }
    const Vec3 &a = tin.vertices[t[k]], &b = tin.vertices[t[(k + 1) % 3]], &c = tin.vertices[t[(k + 2) % 3]];
    s.insert({a.x, a.y, b.x, b.y, c.x, c.y});
  }
  return s;
}

}  // namespace tinopt::test
