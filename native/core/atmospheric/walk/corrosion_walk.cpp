#include "core/atmospheric/walk/corrosion_walk.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/atmospheric/law/law_increment.h"
#include "core/atmospheric/walk/texel_lists.h"
#include "core/util/errors.h"
#include "core/util/random.h"
#include "core/util/release_storage.h"

namespace corrode {

namespace {

void validate(const WalkSettings& s) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InvalidInput(what);
  };
  require(std::isfinite(s.years) && s.years >= 0 && s.years <= 1000, "years must be in [0, 1000]");
  require(std::isfinite(s.thickness) && s.thickness > 0 && s.thickness <= 1, "thickness must be in (0, 1] metres");
  require(std::isfinite(s.galvanic_factor) && s.galvanic_factor >= 1 && s.galvanic_factor <= 1e4,
          "the galvanic factor must be in [1, 1e4]");
  require(s.start_points >= 1 && s.start_points <= 1000000, "start points must be in [1, 1e6]");
  require(std::isfinite(s.pitting_factor) && s.pitting_factor >= 1 && s.pitting_factor <= 1000,
          "the pitting factor must be in [1, 1000]");
  require(std::isfinite(s.pit_share) && s.pit_share >= 0 && s.pit_share <= 1, "pit share must be in [0, 1]");
  require(std::isfinite(s.time_step) && s.time_step > 0 && s.time_step <= 100, "time step must be in (0, 100] years");
  require(std::isfinite(s.delta_spread) && s.delta_spread >= 0 && s.delta_spread < 1, "delta spread must be in [0, 1)");
}

// Random streams of the walk (one Random each, drawn in a fixed order).
enum Stream : std::uint64_t { kWalkStream = 0xa7b1, kStartStream = 0xa7b2, kSweepStream = 0xa7b3 };

// A Poisson count of mean lambda (Knuth's product of uniforms; lambda is at most 1 here), given
// limit = exp(-lambda).
int poisson(double limit, Random& random) {
  int k = 0;
  for (double p = random.uniform(); p > limit; p *= random.uniform()) ++k;
  return k;
}

class Walk {
 public:
  Walk(const TexelSurface& surface, const StartPointSampler& sampler, const CorrosionLaw& law, const WalkSettings& s)
      : surface_(surface), sampler_(sampler), law_(law), s_(s), increment_(law, s.time_step, s.thickness * kIronDensity),
        walk_random_(s.seed, kWalkStream),
        start_random_(s.seed, kStartStream), lists_(surface.count()) {
    const std::size_t n = surface.count();
    cell_.resize(n);
    area_.resize(n);
    r_.corroded_years.resize(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        cell_[i] = Cell{0.0, 0, static_cast<std::uint8_t>(surface.neighbour_count(i)), TexelState::Clean, kNoList, 0};
        area_[i] = surface.area(i);
        r_.corroded_years[i] = -1.0;
      }
    });
    clean_remaining_ = n;
    area_g_ = surface.total_area() * s.galvanic_factor;
    r_.target_mass_g = law.mass_per_area(s.years) * area_g_;
  }

  WalkResult run(Progress::Span progress) {
    progress.report(0.0);
    if (sampler_.empty() || r_.target_mass_g <= 0) {
      finish();
      progress.report(1.0);
      return std::move(r_);
    }
    r_.initial_start_points = add_start_points(static_cast<std::size_t>(s_.start_points), true);
    double next_time = s_.time_step;
    double next_mass = law_.mass_per_area(next_time) * area_g_;
    while (!done()) {
      bool progressed = false, swept = false;
      // Once the interior is large, deepening goes in sweeps (see sweep()); each spread owes one.
      const bool batched = sweeping_ && interior_size() >= kSweepPool;
      if (batched && frontier_size() >= kSweepPool) {
        spread_batch();
        progressed = true;
        if (owed_ >= interior_size() / 4 && !done()) {
          swept = sweeping_ = sweep(static_cast<double>(owed_) / static_cast<double>(interior_size()));
          owed_ = 0;
        }
      } else if (frontier_size() > 0) {
        spread(lists_.at(TexelLists::kFrontier, walk_random_.below(frontier_size())));
        progressed = true;
        if (!batched) {
          deepen_one();
        } else if (++owed_ >= interior_size() / 4 && !done()) {
          swept = sweeping_ = sweep(static_cast<double>(owed_) / static_cast<double>(interior_size()));
          owed_ = 0;
        }
      } else if (clean_remaining_ > 0 && add_start_points(1, true) > 0) {
        // The rust has reached all the metal it can (UV islands or parts no start point fell
        // on, metal cut off by holes) while clean metal remains. The law's mass is that of the
        // whole exposed area (ATMOSPHERIC-WALK.md, mass balance), so the metal not reached starts
        // rusting too, at a start point drawn as seed 001 sect. 3.1 draws them; otherwise the
        // whole surface's mass would go into the rust already there, one ever smaller δ at a time
        // (under a flat law, for practically ever).
        progressed = true;
      } else if (batched) {
        swept = sweeping_ = sweep(1.0);
        progressed = swept || deepen_one();
      } else {
        progressed = deepen_one();
      }
      if (!progressed && add_start_points(1, true) == 0) {
        r_.exhausted = true;  // only holes are left
        break;
      }
      // Surface-state variation: a random number of new points in [0, n0] per time step.
      while (s_.add_start_points && !done() && r_.lost_mass_g >= next_mass) {
        add_start_points(start_random_.below(static_cast<std::uint64_t>(s_.start_points) + 1), false);
        next_time += s_.time_step;
        next_mass = law_.mass_per_area(next_time) * area_g_;
      }
      if ((++r_.steps & 0xffff) == 0 || swept) progress.report(r_.lost_mass_g / r_.target_mass_g);
    }
    // The time each texel corroded: the surface-wide law inverted at the mass lost by then.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cell_.size()), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t k = range.begin(); k != range.end(); ++k)
        if (cell_[k].state != TexelState::Clean) r_.corroded_years[k] = law_.years_for_mass(r_.corroded_years[k] / area_g_);
    });
    finish();
    progress.report(1.0);
    return std::move(r_);
  }

 private:
  static constexpr std::uint8_t kNoList = 0, kFrontier = 1, kInterior = 2;
  static constexpr std::size_t kSweepPool = 65536;  // interior size from which deepening goes in sweeps

  std::size_t frontier_size() const { return lists_.size(TexelLists::kFrontier); }
  std::size_t interior_size() const { return lists_.size(TexelLists::kInterior); }
  static TexelLists::Which which_list(std::uint8_t list) {
    return list == kFrontier ? TexelLists::kFrontier : TexelLists::kInterior;
  }

  // The texels' state into the result's arrays, the walk's own buffers given back first so the
  // result takes their place rather than adding to them.
  void finish() {
    lists_.release();
    // Swapped with an empty one to free the storage (= {} would only clear it).
    release_storage(area_);
    release_storage(batch_);
    const std::size_t n = cell_.size();
    r_.loss.resize(n);
    r_.state.resize(n);
    r_.pit.resize(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t k = range.begin(); k != range.end(); ++k) {
        r_.loss[k] = cell_[k].loss;
        r_.state[k] = cell_[k].state;
        r_.pit[k] = cell_[k].pit;
      }
    });
    // Swapped with an empty one to free the storage (= {} would only clear it).
    release_storage(cell_);
  }

  bool done() const { return r_.lost_mass_g >= r_.target_mass_g; }

  // δ of texel i (seed 001 "calculating δ"): local time from its loss under the (galvanically
  // accelerated) law, the law's increment over the next time step, randomised around it. A pit
  // (`pit`) runs the law the pitting factor p deeper (p = deepest pit / mean loss), so its local
  // time is that of a texel with 1/p of its loss and its increments shrink with depth the way
  // the law's do, rather than digging p x δ(0) at every visit.
  double delta(std::uint32_t i, bool pit = false) {
    return delta_at(cell_[i].loss, pit, walk_random_.uniform(), susceptibility(i));
  }
  // δ's random factor U (seed 001: uniform around 1). With the texel fields, the place's
  // susceptibility (spread s, correlated over millimetres) and wetness times a visit's own draw
  // (spread s/2); without, the visit's draw alone.
  double susceptibility(std::size_t i) const { return s_.fields ? s_.fields->rate(i) : 1.0; }
  double delta_at(double loss, bool pit, double uniform, double susceptibility) const {
    const LossScale& k = loss_scale_[pit ? 1 : 0];
    const double mass = loss * k.mass_per_loss;  // w(t_local) by definition of t_local
    const double dm = increment_(mass);          // w(t_local + Δt) - w(t_local)
    const double spread = s_.fields ? 0.5 * s_.delta_spread : s_.delta_spread;
    const double u = (1.0 - spread + 2.0 * spread * uniform) * susceptibility;
    return dm * k.loss_per_mass * u;
  }

  // Deepening in sweeps. Each iteration deepens a random texel of the interior, so over
  // lambda x (interior size) iterations each interior texel is visited a Poisson(lambda) number
  // of times. A sweep draws those counts per texel from its own counter-based stream and applies
  // them in texel order, in parallel: the same process batched (ATMOSPHERIC-WALK.md), the same on
  // any number of threads. While rust still spreads, the visits its spreads owe are paid in
  // sweeps of a quarter of the interior (lambda 1/4: the interior barely changes meanwhile);
  // once it has reached everything, in sweeps of lambda 1. A sweep that would pass the target
  // is retried smaller; once too small to pay off, it returns false and the step-by-step walk
  // lands on the target exactly.
  //
  // The gains are not kept: a sweep first adds up the mass it would remove, and only once that
  // fits under the target draws the same counts again (the streams are counter-based) to apply
  // them, so no per-texel buffer of gains is needed.
  bool sweep(double wanted_lambda) {
    constexpr double kMinimumVisits = 16384;
    constexpr std::size_t kBlock = 16384;
    const std::size_t n = surface_.count(), pool = interior_size(), blocks = (n + kBlock - 1) / kBlock;
    std::vector<double> block_mass(blocks);
    std::vector<std::size_t> block_visits(blocks);
    // Texel k's loss after its visits of this sweep (its count of visits in `count`).
    const auto swept_loss = [&](std::size_t k, std::uint64_t stream, double limit, int& count) {
      Random random(s_.seed, stream, k);
      count = poisson(limit, random);
      const bool pit = cell_[k].pit != 0;
      double loss = cell_[k].loss;
      for (int v = 0; v < count && loss < s_.thickness; ++v)
        loss = std::min(s_.thickness, loss + delta_at(loss, pit, random.uniform(), susceptibility(k)));
      return loss;
    };
    double lambda = wanted_lambda;
    for (int attempt = 0; attempt < 16; ++attempt) {
      if (lambda * static_cast<double>(pool) < kMinimumVisits) return false;
      const std::uint64_t stream = kSweepStream + (++sweeps_ << 8);
      const double limit = std::exp(-lambda);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks), [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t b = range.begin(); b != range.end(); ++b) {
          double mass = 0;
          std::size_t visits = 0;
          for (std::size_t k = b * kBlock; k < std::min(n, (b + 1) * kBlock); ++k) {
            if (cell_[k].list != kInterior) continue;
            int count = 0;
            const double gain = swept_loss(k, stream, limit, count) - cell_[k].loss;
            mass += gain * area_[k] * kIronDensity;
            visits += static_cast<std::size_t>(count);
          }
          block_mass[b] = mass;
          block_visits[b] = visits;
        }
      });
      double mass = 0;
      std::size_t visits = 0;
      for (std::size_t b = 0; b < blocks; ++b) mass += block_mass[b], visits += block_visits[b];
      if (r_.lost_mass_g + mass >= r_.target_mass_g) {
        lambda *= 0.5 * (r_.target_mass_g - r_.lost_mass_g) / mass;
        continue;
      }
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kBlock), [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          if (cell_[k].list != kInterior) continue;
          int count = 0;
          const double gain = swept_loss(k, stream, limit, count) - cell_[k].loss;
          if (gain > 0) cell_[k].loss += gain;
        }
      });
      // Holes in texel order (each changes the interior list): an interior texel was below the
      // thickness before the sweep, so one at it now went through in this sweep.
      for (std::size_t k = 0; k < n; ++k)
        if (cell_[k].list == kInterior && cell_[k].loss >= s_.thickness * (1 - 1e-12)) make_hole(static_cast<std::uint32_t>(k));
      r_.lost_mass_g += mass;
      r_.steps += visits;
      return true;
    }
    return false;
  }

  // Spreads in a batch: an eighth of the frontier's size of random frontier picks, made in
  // texel order so that memory is walked forwards rather than at random (the map is far larger
  // than the caches). A pick that has meanwhile lost its last clean neighbour is skipped; texels
  // rusted in the batch spread from the next one. Each spread owes one deepening (see sweep()).
  void spread_batch() {
    batch_.resize(frontier_size() / 8);
    for (std::uint32_t& texel : batch_) texel = lists_.at(TexelLists::kFrontier, walk_random_.below(frontier_size()));
    std::sort(batch_.begin(), batch_.end());
    for (std::uint32_t texel : batch_) {
      if (done()) break;
      if (cell_[texel].list != kFrontier) continue;
      spread(texel);
      ++owed_;
      ++r_.steps;
    }
  }

  // One step of deepening (seed 001 sect. 3.2): a random corroded texel with no clean
  // neighbour. Pits (pitting mode) are chosen as often as the others, but each visit digs the
  // pitting factor deeper: the deepest pits stand at about that factor times the mean loss, the
  // paper's definition of the pitting factor.
  bool deepen_one() {
    if (done() || interior_size() == 0) return false;
    const std::uint32_t p = lists_.at(TexelLists::kInterior, walk_random_.below(interior_size()));
    deepen(p, delta(p, cell_[p].pit != 0));
    return true;
  }

  // Removes thickness from texel i, ending exactly on the target mass; a hole when it goes through.
  void deepen(std::uint32_t i, double d) {
    d = std::min(d, s_.thickness - cell_[i].loss);
    const double area_rho = area_[i] * kIronDensity;
    double mass = d * area_rho;
    if (r_.lost_mass_g + mass >= r_.target_mass_g) {
      mass = r_.target_mass_g - r_.lost_mass_g;
      d = mass / area_rho;
    }
    cell_[i].loss += d;
    r_.lost_mass_g = std::min(r_.target_mass_g, r_.lost_mass_g + mass);
    if (cell_[i].loss >= s_.thickness * (1 - 1e-12)) make_hole(i);
  }

  void make_hole(std::uint32_t i) {
    cell_[i].loss = s_.thickness;
    cell_[i].state = TexelState::Hole;
    ++r_.holes;
    unlist(i);
  }

  void spread(std::uint32_t from) {
    std::uint32_t clean[kMaxNeighbours];
    std::size_t count = 0;
    surface_.for_each_neighbour(from, [&](std::uint32_t j) {
      if (cell_[j].state == TexelState::Clean) clean[count++] = j;
    });
    corrode(clean[walk_random_.below(count)], false);
  }

  // Texel c turns to rust: it joins the lists, its neighbours lose a clean neighbour, and it
  // loses its first δ.
  void corrode(std::uint32_t c, bool start_point) {
    cell_[c].state = TexelState::Corroded;
    r_.corroded_years[c] = r_.lost_mass_g;  // turned into years at the end of the run
    --clean_remaining_;
    surface_.for_each_neighbour(c, [&](std::uint32_t j) {
      --cell_[j].clean;
      if (cell_[j].clean == 0 && cell_[j].list == kFrontier) {
        unlist(j);
        enlist(j, kInterior);
      }
    });
    enlist(c, cell_[c].clean > 0 ? kFrontier : kInterior);
    // Pitting mode: pits start at the start points ("a localised surface defect", seed 001
    // sect. 2.2) and at a random share of the texels rust reaches.
    if (s_.pitting && (s_.fields ? s_.fields->pit(c) : start_point || walk_random_.uniform() < s_.pit_share))
      cell_[c].pit = 1;
    deepen(c, delta(c));
  }

  // Draws `count` start points; a point on a texel already corroded is lost (it is rust already).
  // With `must`, keeps drawing (a bounded number of times) until one lands on clean metal.
  std::size_t add_start_points(std::size_t count, bool must) {
    std::size_t added = 0;
    const std::size_t tries = must ? count * 64 + 64 : count;
    for (std::size_t k = 0; k < tries && added < count && clean_remaining_ > 0 && !done(); ++k) {
      const SurfacePoint p = sampler_.draw(start_random_);
      const std::int64_t texel = surface_.texel_near(p.triangle, p.barycentric[0], p.barycentric[1], p.barycentric[2]);
      if (texel < 0 || cell_[static_cast<std::size_t>(texel)].state != TexelState::Clean) continue;
      corrode(static_cast<std::uint32_t>(texel), true);
      ++added;
    }
    if (must && added == 0 && clean_remaining_ > 0 && !done()) {
      // The draws keep landing on rust (few clean texels left): take the next clean texel that
      // can start, from a random place in texel order.
      const std::size_t n = surface_.count(), from = start_random_.below(n);
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t texel = (from + k) % n;
        if (cell_[texel].state != TexelState::Clean || sampler_.weight(surface_.triangle(texel)) <= 0) continue;
        corrode(static_cast<std::uint32_t>(texel), true);
        ++added;
        break;
      }
    }
    r_.start_points += added;
    return added;
  }

  void enlist(std::uint32_t i, std::uint8_t which) {
    cell_[i].list = which;
    cell_[i].slot = lists_.push_back(which_list(which), i);
  }

  void unlist(std::uint32_t i) {
    if (cell_[i].list == kNoList) return;
    const TexelLists::Which list = which_list(cell_[i].list);
    const std::uint32_t slot = cell_[i].slot, last = lists_.back(list);
    lists_.set(list, slot, last);
    cell_[last].slot = slot;
    lists_.pop_back(list);
    cell_[i].list = kNoList;
  }

  const TexelSurface& surface_;
  const StartPointSampler& sampler_;
  const CorrosionLaw& law_;
  const WalkSettings& s_;
  const LawIncrement increment_;  // the law over one step from a texel's loss, tabulated
  // Loss (metres) to the mass per area the law runs on and back: the galvanic factor g runs the
  // law g times faster (w = loss rho / g), a pit the pitting factor times deeper; [1] for pits.
  // Products rather than quotients: a visit's chain of dependent operations is its cost.
  struct LossScale {
    double mass_per_loss, loss_per_mass;
    explicit LossScale(double scale) : mass_per_loss(kIronDensity / scale), loss_per_mass(scale / kIronDensity) {}
  };
  const std::array<LossScale, 2> loss_scale_{LossScale(s_.galvanic_factor), LossScale(s_.galvanic_factor * s_.pitting_factor)};
  Random walk_random_, start_random_;
  WalkResult r_;
  TexelLists lists_;  // the frontier and the interior
  // What a step touches of a texel, in 16 bytes: steps pick texels at random, so each one
  // costs a cache miss or two rather than one per array. Trivial, so the cells of a large map
  // are written once, in parallel, rather than constructed one by one.
  struct Cell {
    double loss;           // metres
    std::uint32_t slot;    // position in its list
    std::uint8_t clean;    // clean neighbours (a texel has at most kMaxNeighbours)
    TexelState state;
    std::uint8_t list;
    std::uint8_t pit;
  };
  LargeVector<Cell> cell_;
  LargeVector<double> area_;  // per texel, m^2 (TexelSurface::area, looked up once)
  std::size_t clean_remaining_ = 0;
  std::uint64_t sweeps_ = 0;
  std::vector<std::uint32_t> batch_;  // texels picked for a batch of spreads
  std::size_t owed_ = 0;  // deepening visits owed by the spreads since the last sweep
  bool sweeping_ = true;  // off once a sweep would be too small: the rest goes step by step
  double area_g_ = 0;
};

}  // namespace

WalkResult run_corrosion_walk(const TexelSurface& surface, const StartPointSampler& sampler,
                              const CorrosionLaw& law, const WalkSettings& settings, Progress::Span progress) {
  validate(settings);
  return Walk(surface, sampler, law, settings).run(progress);
}

}  // namespace corrode
