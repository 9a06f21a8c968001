// One radar frame: RadarSimulator::simulate()'s body, included twice by radar_sim.cpp as the member
// MRIO_FRAME_FN, once for the baseline x86-64 and once under a target("avx2") pragma. The same float operations
// in both (AVX2 without FMA rounds every operation as SSE2 does), so the same bytes: test_radar_sim.cpp's
// RadarSimIsa checks it. Every header it needs is included before, outside the pragma, so that the inline
// functions they define stay baseline code wherever the linker takes them from; what must run as AVX2 here is
// inlined into the body (fast_math.hpp's functions are always_inline for that).
RadarFrame RadarSimulator::MRIO_FRAME_FN(TimeNs t, std::uint64_t frame, const Eigen::Isometry3d& T_world_radar,
                                         const Eigen::Vector3d& v_radar, std::uint64_t stream,
                                         ZeroDopplerProfile* zero_doppler, const std::vector<WalkerPose>* walkers,
                                         RadarSimTimings* timings) const {
  // Stage times, when asked for: each mark() adds the thread CPU time since the last to one stage (CPU time:
  // on a busy machine wall time would count the other processes' turns too).
  auto cpu_now = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  double last_mark = timings ? cpu_now() : 0.0;
  auto mark = [&](double RadarSimTimings::*stage) {
    if (!timings) return;
    const double now = cpu_now();
    timings->*stage += now - last_mark;
    last_mark = now;
  };
  Rng rng(derive_seed(seed_, 1000 + stream));
  Rng fa(derive_seed(derive_seed(seed_, 0xFA15EULL), stream));  // receiver-noise false alarms
  const RadarPhenomena& ph = config_.phenomena;
  const double res = derived_.range_resolution_m;
  const double v_res = derived_.radial_velocity_resolution_mps;
  const int n_range = derived_.num_range_bins;
  const int n_dop = derived_.num_doppler_bins;
  const double max_range = std::min(derived_.max_range_usable_m, cfg_.cfar_range_max_m);
  const double lambda = derived_.wavelength_m;
  const double k_snr = std::pow(10.0, config_.snr_reference_db / 10.0) * 1e4;  // (10 m)^4 in the radar equation
  const Eigen::Matrix3f R_wr = T_world_radar.linear().cast<float>();
  const Eigen::Vector3f origin = T_world_radar.translation().cast<float>();
  const Eigen::Vector3f v_r = v_radar.cast<float>();
  const Eigen::Matrix3f R_rw = R_wr.transpose();
  using fast::rotate;  // R v as Eigen rounds it, inline
  // Two-way antenna gain towards u (radar frame): one-way -3 dB at half the beamwidth.
  const double half_az = config_.beamwidth_az_deg / 2, half_el = config_.beamwidth_el_deg / 2;
  // Only the squares of the angles count: |azimuth| = acos of x over the horizontal norm, elevation = pi/2 - acos z.
  const float inv_az = static_cast<float>(180 / kPi / half_az), inv_el = static_cast<float>(180 / kPi / half_el);
  auto two_way = [inv_az, inv_el](const Eigen::Vector3f& u) {
    const float h = std::sqrt(u.x() * u.x() + u.y() * u.y());
    const float az = (h > 1e-12f ? fast::acos(std::clamp(u.x() / h, -1.0f, 1.0f)) : 0.0f) * inv_az;
    const float el = (1.57079632679489662f - fast::acos(std::clamp(u.z(), -1.0f, 1.0f))) * inv_el;
    const float q = az * az + el * el;  // 10^(-0.6 q), nothing past 10^-36
    return q < 60.0f ? static_cast<double>(std::exp(-1.38155106f * q)) : 0.0;
  };

  RadarFrame out;
  out.scan.t = t;
  out.scan.frame = frame;
  out.rays = static_cast<int>(directions_.size());

  // Per-thread scratch reused across frames: no allocation (and no page faults) in the steady state.
  thread_local Workspace ws;
  std::vector<Hit>& hits = ws.hits;
  std::vector<Cell>& cells = ws.cells;
  std::vector<HitLink>& links = ws.links;
  std::vector<int>& cell_index = ws.cell_index;  // dense range x Doppler index of cells with energy (-1: none)
  hits.clear();
  cells.clear();
  links.clear();
  ws.pending.clear();
  cell_index.assign(static_cast<std::size_t>(n_range) * static_cast<std::size_t>(n_dop), -1);
  auto key = [n_dop](int rb, int db) { return rb * n_dop + db; };
  auto cell_index_at = [&](int rb, int db) {
    int& idx = cell_index[static_cast<std::size_t>(key(rb, db))];
    if (idx < 0) {
      idx = static_cast<int>(cells.size());
      cells.emplace_back();
      cells.back().range_bin = rb;
      cells.back().doppler_bin = db;
    }
    return idx;
  };
  auto cell_at = [&](int rb, int db) -> Cell& { return cells[static_cast<std::size_t>(cell_index_at(rb, db))]; };

  // Backscatter per unit solid angle of a surface seen at incidence theta (footprint R^2 dOmega / cos theta
  // folded in): Lambertian diffuse plus a Gaussian specular lobe that only returns near normal incidence.
  auto backscatter = [](const Shading& m, float cos_i) {
    const float theta = fast::acos(std::clamp(cos_i, 0.0f, 1.0f));
    const float x = theta * theta * m.lobe;  // past 80 the lobe is under 1e-34 of its peak: nothing
    return static_cast<double>(m.diffuse * cos_i + (x < 80.0f ? m.specular * std::exp(-x) * m.lobe : 0.0f));
  };

  // clutterRemoval: the chip subtracts each range bin's mean over the Nl chirps of a TX before the Doppler
  // FFT. A return at f Doppler bins keeps, in its own bin, the power left after its DC projection
  // sin(pi f) / (Nl sin(pi f / Nl)) is taken out: all of a static one (f = 0), nearly none of a fast one.
  const int n_loops = std::max(cfg_.frame.num_loops, 1);
  // `bin`: f rounded to the nearest bin (halves away from zero), as the return is quantised below.
  auto clutter_pass = [n_loops](double f, long bin) {
    if (bin != 0) return 1.0;  // its DC leaks into bin 0, not its own
    const double x = kPi * f;
    const double dc = std::fabs(x) < 1e-9 ? 1.0 : std::sin(x) / (n_loops * std::sin(x / n_loops));
    return (1.0 - dc) * (1.0 - dc);
  };

  // Geometric speckle: a patch of surface is an object's speckle_cell_m grid cell; its key seeds its phase.
  const bool geometric = ph.fluctuation && config_.speckle == Speckle::kGeometric;
  const float inv_cell = static_cast<float>(1.0 / config_.speckle_cell_m);
  // A patch scatters from its centre, fixed in the world: turning the radar on the spot slides its rays
  // across the patches but leaves each patch's phase alone; moving it changes each patch's path differently.
  struct Patch {
    std::uint64_t key = 0;
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  };
  auto patch = [&](int object, const Eigen::Vector3f& p_world) {
    Patch pa;
    std::uint64_t x = patch_seed_[static_cast<std::size_t>(object)];
    for (int a = 0; a < 3; ++a) {
      const float cell = std::floor(p_world[a] * inv_cell);
      x = derive_seed(x, static_cast<std::uint64_t>(static_cast<std::int64_t>(cell)));
      pa.centre[a] = (cell + 0.5f) / inv_cell;
    }
    pa.key = x;
    return pa;
  };

  // `place`: with geometric speckle, the key of what scatters (its random phase is drawn from it; 0: drawn
  // per frame, as for a walker). `radial`: the return's radial velocity [m/s] where it is not that of a
  // static point seen along u_radar (-v . u): a walker's, a path with legs in two directions, 0 for what is
  // fixed to the radar (near field).
  // `ray`: u_radar is that primary ray's direction, whose steering phasors are precomputed (the same values).
  auto add = [&](double range, const Eigen::Vector3f& u_radar, double gain_sigma, int object, SourceKind kind,
                 std::uint64_t place = 0, std::optional<double> radial = std::nullopt, int ray = -1) {
    if (range <= 0.05 || range > max_range) return;
    const double v_rad = radial ? *radial : -static_cast<double>(v_r.dot(u_radar));
    double snr = k_snr * gain_sigma / (range * range);
    const double f_dop = v_rad / v_res;  // Doppler in bins
    const long bin = round_half_away(f_dop);
    if (cfg_.clutter_removal) snr *= clutter_pass(f_dop, bin);
    if (snr < 1e-3) return;  // far below the noise: cannot matter
    // Built where it is stored (a copy from the stack, written field by field and read back wide, stalls).
    const int hi = static_cast<int>(hits.size());
    Hit& h = hits.emplace_back();
    h.amp = static_cast<float>(std::sqrt(snr));
    h.w_x = -u_radar.y();
    h.kind = kind;
    h.object = object;
    h.p_radar = u_radar * static_cast<float>(range);
    const float amp = h.amp;
    // Two-way carrier phase, reduced in double (ranges of metres are thousands of wavelengths).
    const double cycles = 2.0 * range / lambda;
    double phase = 2.0 * kPi * (cycles - std::floor(cycles));
    if (geometric && place) {
      std::uint64_t x = place;
      phase += 2.0 * kPi * static_cast<double>(splitmix64(x) >> 11) * 0x1.0p-53;
    } else if (ph.fluctuation) {
      phase += 2.0 * kPi * rng.uniform();
    }
    // Quantised and wrapped at +-v_max.
    int db = static_cast<int>(bin) + n_dop / 2;                      // index 0..n-1 holds -n/2..n/2-1
    if (db < 0 || db >= n_dop) db = ((db % n_dop) + n_dop) % n_dop;  // an alias (no integer division else)
    // Range: split between the two nearest bins (power preserving), as the windowed FFT spreads a tone.
    const double rb_f = range / res;
    const int rb0 = static_cast<int>(std::floor(rb_f));
    const double frac = rb_f - rb0;
    // Its phasors go into the cells' sums after every return is in (accumulate_pending, below); the device's
    // mismatch and the .cfg's compensation multiply each cell's sums once after that, before the receiver noise.
    PendingReturn& pr = ws.pending.emplace_back();
    pr.amp = amp;
    pr.phase = static_cast<float>(phase);
    if (ray >= 0) {
      const Steering& st = ray_steering_[static_cast<std::size_t>(ray)];
      pr.steered = true;
      pr.step_x = st.step_x;
      pr.el_phase = st.el_phase;
    } else {
      pr.arg_x = step_x_arg(u_radar);
      pr.arg_el = el_phase_arg(u_radar);
    }
    for (int s = 0; s < 2; ++s) {
      const int rb = rb0 + s;
      const float w = static_cast<float>(std::sqrt(s == 0 ? 1.0 - frac : frac));
      if (rb < 0 || rb >= n_range || w < 1e-3f) continue;
      const int ci = cell_index_at(rb, db);
      Cell& c = cells[static_cast<std::size_t>(ci)];
      pr.w[s] = w;
      pr.cell[s] = ci;
      links.push_back({hi, c.first_hit});
      c.first_hit = static_cast<int>(links.size()) - 1;
    }
  };

  // Primary rays.
  std::vector<Eigen::Vector3f>& dirs_world = ws.dirs_world;
  dirs_world.resize(directions_.size());
  for (std::size_t i = 0; i < directions_.size(); ++i) dirs_world[i] = rotate(R_wr, directions_[i]);
  std::vector<RayHit>& rays = ws.rays;
  rays.resize(directions_.size());
  ws.resize_bounces(0);
  ws.resize_paths(0);
  ws.bounce_cand.clear();
  ws.bounce_bits[0].clear();
  ws.bounce_bits[1].clear();
  thread_local std::vector<Shading> bodies;  // the walkers' skin and clothes, this frame
  bodies.clear();
  if (walkers)
    for (const WalkerPose& w : *walkers)
      bodies.push_back(shading(Material{"body", w.reflectivity, 0.2, 15.0, 0.5, 0.0, 0.0}));
  mark(&RadarSimTimings::primary_s);  // the set-up so far
  caster_.cast_fan(origin, dirs_world.data(), static_cast<int>(dirs_world.size()), static_cast<float>(max_range * 1.02),
                   rays.data());
  mark(&RadarSimTimings::primary_cast_s);
  // Walkers: the bodies a ray meets before the scene take its return (their patch speckle is drawn per frame:
  // limbs move); nothing behind them is seen, and nothing bounces off them.
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const RayHit& r = rays[i];
    if (walkers && !walkers->empty()) {
      float t_best = r.hit ? r.distance : static_cast<float>(max_range);
      int who = -1;
      Eigen::Vector3f n_best;
      for (std::size_t w = 0; w < walkers->size(); ++w) {
        float t_w;
        Eigen::Vector3f n_w;
        if ((*walkers)[w].intersect(origin, dirs_world[i], t_best, &t_w, &n_w))
          t_best = t_w, who = static_cast<int>(w), n_best = n_w;
      }
      if (who >= 0) {
        const WalkerPose& wp = (*walkers)[static_cast<std::size_t>(who)];
        const Eigen::Vector3f p = origin + t_best * dirs_world[i];
        const Eigen::Vector3f v_own = rotate(R_rw, wp.surface_velocity(p.cast<double>()).cast<float>());
        add(t_best, directions_[i],
            ray_gain_[i] * backscatter(bodies[static_cast<std::size_t>(who)], -n_best.dot(dirs_world[i])), who,
            SourceKind::kActor, 0, static_cast<double>((v_own - v_r).dot(directions_[i])));
        continue;
      }
    }
    if (!r.hit) continue;
    const Shading& m = object_shading_[static_cast<std::size_t>(r.object)];
    const float cos_i = -r.normal.dot(dirs_world[i]);
    const double gain = ray_gain_[i] * backscatter(m, cos_i);
    const Patch pa = geometric ? patch(r.object, origin + r.distance * dirs_world[i]) : Patch{};
    const std::uint64_t place = pa.key;
    if (geometric) {
      // The patch's centre is where it scatters from: its range, its direction (the ray's gain and solid angle).
      const Eigen::Vector3f to = pa.centre - origin;
      const float range = to.norm();
      add(range, rotate(R_rw, to / range), gain, r.object, SourceKind::kDirect, place);
    } else {
      add(r.distance, directions_[i], gain, r.object, SourceKind::kDirect, 0, std::nullopt, static_cast<int>(i));
    }
    if (!ph.multipath || m.specular_d < config_.multipath_min_specular) continue;
    // Mirror power reflectance: the specular fraction times the Rayleigh roughness loss
    // exp(-(4 pi h cos(theta) / lambda)^2) (Beckmann), taken on the way out and back.
    const double g = m.height_term * cos_i / lambda;
    const double reflect = m.specular_d * std::exp(-g * g);
    // Skip bounces that could not reach -30 dB of the noise even off the brightest surface of the scene (a
    // 3-leg path takes the mirror once).
    const double reflect_paths = ph.asymmetric_multipath ? reflect : reflect * reflect;
    if (k_snr * ray_gain_[i] * max_backscatter_ * reflect_paths / (r.distance * r.distance) < 1e-3) continue;
    // Mirror bounce radar -> P1 -> P2 -> P1 -> radar: the image of P2 appears along the first leg at R1 + R2.
    const Eigen::Vector3f d = dirs_world[i];
    const Eigen::Vector3f d2 = d - 2.0f * d.dot(r.normal) * r.normal;
    // A rough mirror blurs its image: draw the bounce from the specular lobe (Monte Carlo over rays), below.
    // Geometric speckle draws it from the patch: a still radar sees the same bounce every frame.
    std::uint64_t patch_bits = place;
    const std::uint64_t b1 = geometric ? splitmix64(patch_bits) : rng.next();
    const std::uint64_t b2 = geometric ? splitmix64(patch_bits) : rng.next();
    ws.bounce_cand.push_back({static_cast<int>(i), d2, m.bounce_rough, static_cast<float>(reflect), place, pa.centre});
    ws.bounce_bits[0].push_back(b1);
    ws.bounce_bits[1].push_back(b2);
  }
  // The bounces' lobe draws, all at once (a loop that vectorises), then the bounces that leave their surface.
  const int n_cand = static_cast<int>(ws.bounce_cand.size());
  for (std::vector<float>& v : ws.bounce_normal) v.resize(static_cast<std::size_t>(n_cand));
  fast::normal_pairs(ws.bounce_bits[0].data(), n_cand, ws.bounce_normal[0].data(), ws.bounce_normal[1].data());
  fast::normal_pairs(ws.bounce_bits[1].data(), n_cand, ws.bounce_normal[2].data(), ws.bounce_normal[3].data());
  ws.resize_bounces(static_cast<std::size_t>(n_cand));  // a slot for each, cut to the bounces kept below
  std::size_t n_bounces = 0;
  for (int c = 0; c < n_cand; ++c) {
    const Workspace::BounceCandidate& bc = ws.bounce_cand[static_cast<std::size_t>(c)];
    const std::size_t i = static_cast<std::size_t>(bc.ray);
    const RayHit& r = rays[i];
    const std::size_t k = static_cast<std::size_t>(c);
    Eigen::Vector3f d2 = bc.d2;
    d2 += bc.rough * Eigen::Vector3f(ws.bounce_normal[0][k], ws.bounce_normal[1][k], ws.bounce_normal[2][k]);
    d2.normalize();
    if (d2.dot(r.normal) <= 0.0f) continue;
    const Eigen::Vector3f p1 = origin + r.distance * dirs_world[i] + 1e-3f * r.normal;
    const float remaining = static_cast<float>(max_range) - r.distance;
    if (remaining <= 0.1f) continue;
    const std::size_t nb = n_bounces++;
    ws.bounce_origin[nb] = p1;
    ws.bounce_dir[nb] = d2;
    ws.bounce_max[nb] = remaining;
    ws.bounce_ray[nb] = bc.ray;
    ws.bounce_group[nb] = ray_group(r.object, d2);
    ws.bounce_reflect[nb] = bc.reflect;
    ws.bounce_place[nb] = bc.place;
    ws.bounce_centre[nb] = bc.centre;
  }
  ws.resize_bounces(n_bounces);
  mark(&RadarSimTimings::primary_s);
  // The bounces, cast in packets of alike rays.
  const int n_bounce = static_cast<int>(ws.bounce_ray.size());
  const int n_groups = 8 * static_cast<int>(scene_.objects.size());
  out.secondary_rays = n_bounce;
  ws.bounce_hits.resize(static_cast<std::size_t>(n_bounce));
  caster_.cast_many(ws.bounce_origin.data(), ws.bounce_dir.data(), ws.bounce_max.data(), n_bounce,
                    ws.bounce_hits.data(), ws.bounce_group.data(), n_groups);
  mark(&RadarSimTimings::bounce_cast_s);
  if (ph.asymmetric_multipath) ws.resize_paths(static_cast<std::size_t>(n_bounce));  // cut to the paths below
  std::size_t n_paths = 0;
  for (int b = 0; b < n_bounce; ++b) {
    const RayHit& r2 = ws.bounce_hits[static_cast<std::size_t>(b)];
    if (!r2.hit) continue;
    const std::size_t i = static_cast<std::size_t>(ws.bounce_ray[static_cast<std::size_t>(b)]);
    const Eigen::Vector3f& p1 = ws.bounce_origin[static_cast<std::size_t>(b)];
    const Eigen::Vector3f& d2 = ws.bounce_dir[static_cast<std::size_t>(b)];
    const double reflect = ws.bounce_reflect[static_cast<std::size_t>(b)];
    // A bounce that comes straight back passes the radar itself: its platform shadows it.
    const float along = (origin - p1).dot(d2);
    if (along > 0.0f && along < r2.distance && (p1 + along * d2 - origin).norm() < config_.platform_radius_m) continue;
    const Shading& m2 = object_shading_[static_cast<std::size_t>(r2.object)];
    const float cos2 = -r2.normal.dot(d2);
    const Patch pb = geometric ? patch(r2.object, p1 + r2.distance * d2) : Patch{};
    const Eigen::Vector3f& c1 = ws.bounce_centre[static_cast<std::size_t>(b)];
    const double gain = ray_gain_[i] * backscatter(m2, cos2) * reflect * reflect;
    if (geometric) {
      // The image of the second patch along the leg to the first patch, both at their centres.
      const Eigen::Vector3f to = c1 - origin;
      const float leg = to.norm();
      add(leg + (pb.centre - c1).norm(), rotate(R_rw, to / leg), gain, r2.object, SourceKind::kMultipath,
          derive_seed(ws.bounce_place[static_cast<std::size_t>(b)], pb.key));
    } else {
      add(rays[i].distance + r2.distance, directions_[i], gain, r2.object, SourceKind::kMultipath, 0, std::nullopt,
          static_cast<int>(i));
    }
    if (ph.asymmetric_multipath) {
      // The 3-leg paths need the target to face the radar and see it: one occlusion ray each, cast below.
      const Eigen::Vector3f p2 = p1 + r2.distance * d2;
      const Eigen::Vector3f to = p2 - origin;
      const float r3 = to.norm();
      if (r3 < 0.1f || r2.normal.dot(to) >= 0.0f) continue;
      const Eigen::Vector3f u3_world = to / r3;
      const Eigen::Vector3f u3 = rotate(R_rw, u3_world);
      // Bistatic scatter at the target, from d2 into -u3: diffuse sqrt(cos_in cos_out) (reciprocal) and the
      // specular lobe on the half-angle between the normal and the bisector (monostatic: the incidence angle).
      const float cos_out = -r2.normal.dot(u3_world);
      const Eigen::Vector3f half = (-d2 - u3_world).normalized();
      const float theta_h = fast::acos(std::clamp(r2.normal.dot(half), 0.0f, 1.0f));
      const float lobe = m2.lobe;
      const double bistatic = m2.diffuse_d * std::sqrt(std::max(0.0f, cos2 * cos_out)) +
                              m2.specular_d * std::exp(-theta_h * theta_h * lobe) * lobe;
      // Lit over R1 + R2 (through the mirror), heard over R3, with one-way antenna gains at both ends: the
      // ray's two-way gain times sqrt(G(u3) / G(u1)). add() divides by the apparent range squared.
      const double range = 0.5 * (rays[i].distance + r2.distance + r3);
      const double path_gain =
          ray_gain_[i] * std::sqrt(two_way(u3) / ray_two_way_[i]) * bistatic * reflect / (static_cast<double>(r3) * r3);
      if (k_snr * path_gain < 1e-3 || range > max_range) continue;  // far below the noise: no occlusion ray
      const std::size_t np = n_paths++;
      ws.asym[np] = {b, path_gain * range * range, range, pb.key};
      ws.asym_origin[np] = origin;
      ws.asym_dir[np] = u3_world;
      ws.asym_max[np] = r3 - 0.02f;
      ws.asym_group[np] = ray_group(r2.object, u3_world);
    }
  }
  if (ph.asymmetric_multipath) {
    ws.resize_paths(n_paths);
  }
  mark(&RadarSimTimings::bounce_s);
  if (ph.asymmetric_multipath) {
    const int n_asym = static_cast<int>(ws.asym.size());
    ws.asym_blocked.resize(static_cast<std::size_t>(n_asym));
    caster_.occluded_many(ws.asym_origin.data(), ws.asym_dir.data(), ws.asym_max.data(), n_asym, ws.asym_blocked.data(),
                          ws.asym_group.data(), n_groups);
    out.secondary_rays += n_asym;
    for (int a = 0; a < n_asym; ++a) {
      if (ws.asym_blocked[static_cast<std::size_t>(a)]) continue;  // the target does not see the radar
      const Workspace::AsymPath& path = ws.asym[static_cast<std::size_t>(a)];
      const std::size_t b = static_cast<std::size_t>(path.bounce);
      const int object = ws.bounce_hits[b].object;
      const Eigen::Vector3f u3 = rotate(R_rw, ws.asym_dir[static_cast<std::size_t>(a)]);
      const Eigen::Vector3f& u1 = directions_[static_cast<std::size_t>(ws.bounce_ray[b])];
      const double radial = -0.5 * static_cast<double>(v_r.dot(u1 + u3));
      const std::uint64_t place = geometric ? derive_seed(ws.bounce_place[b], path.target ^ 0xA5) : 0;
      add(path.range, u3, path.gain, object, SourceKind::kMultipath, place, radial);  // heard from the target
      add(path.range, u1, path.gain, object, SourceKind::kMultipath, place, radial,   // heard through the mirror
          ws.bounce_ray[b]);
    }
  }

  mark(&RadarSimTimings::three_leg_s);
  // Point scatterers (edges, screws, fixtures): visible ones return by the point-target radar equation.
  const float cos_half_az = static_cast<float>(std::cos(config_.fov_az_deg / 2 * kPi / 180));
  const float sin_half_el = static_cast<float>(std::sin(config_.fov_el_deg / 2 * kPi / 180));
  for (std::size_t si = 0; si < scene_.scatterers.size(); ++si) {
    const PointScatterer& ps = scene_.scatterers[si];
    const Eigen::Vector3f to = ps.p_world - origin;
    const float dist = to.norm();
    if (dist < 0.1f || dist > max_range) continue;
    const Eigen::Vector3f u_w = to / dist;
    const Eigen::Vector3f u = rotate(R_rw, u_w);
    if (u.z() > sin_half_el || u.z() < -sin_half_el) continue;
    const float horiz = std::hypot(u.x(), u.y());
    if (horiz <= 0.0f || u.x() / horiz < cos_half_az) continue;
    if (caster_.occluded(origin, u_w, dist - 0.02f)) continue;
    add(dist, u, two_way(u) * ps.rcs_m2 / (static_cast<double>(dist) * dist), ps.object, SourceKind::kDirect,
        derive_seed(seed_, 0x5CA7000ULL + si));
  }

  if (ph.near_field) {
    // snr = k_snr * gain / range^2 in add(): the gain that gives each its SNR at its range.
    for (std::size_t ni = 0; ni < near_field_.size(); ++ni) {
      const auto& r = near_field_[ni];
      add(r.range_m, r.u, r.snr * r.range_m * r.range_m / k_snr, -1, SourceKind::kNearField,
          derive_seed(seed_, 0x4EA2000ULL + ni), 0.0);
    }
  }

  mark(&RadarSimTimings::scatterers_s);
  accumulate_pending(ws.pending, cells, grid_, array_);
  mark(&RadarSimTimings::accumulate_s);

  // Receiver noise: unit power per antenna (complex Gaussian), so cell power reads directly as SNR.
  // The chip's detection matrix is the antenna average of log magnitudes; CFAR compares those dB values
  // (a geometric mean over the window, far less masked by one strong neighbour than a power average).
  const float noise_sigma = static_cast<float>(std::sqrt(0.5));
  if (fa_rate_ > 0.0) {
    // Receiver-noise false alarms: the noise cells whose detection value reaches fa_tail_'s threshold this frame, each
    // with its CFAR windows and neighbours, so that the chip's tests below judge them as any other cell.
    const int n = fa.poisson_any_mean(fa_rate_);
    for (int i = 0; i < n; ++i) {
      const int rb =
          fa_rb_[0] + std::min(static_cast<int>(fa.uniform() * (fa_rb_[1] - fa_rb_[0] + 1)), fa_rb_[1] - fa_rb_[0]);
      const int ds =
          fa_db_[0] + std::min(static_cast<int>(fa.uniform() * (fa_db_[1] - fa_db_[0] + 1)), fa_db_[1] - fa_db_[0]);
      const int db = ds + n_dop / 2;
      const double value = fa_tail_.draw(fa.uniform());
      if (cell_index[static_cast<std::size_t>(key(rb, db))] >= 0) continue;  // a cell with a return: its own noise
      for (int k = -(cfar_.gr + cfar_.wr); k <= cfar_.gr + cfar_.wr; ++k)
        if (k != 0 && rb + k >= 0 && rb + k < n_range) cell_at(rb + k, db);
      for (int k = -(cfar_.gd + cfar_.wd); k <= cfar_.gd + cfar_.wd; ++k)
        if (k != 0) cell_at(rb, ((db + k) % n_dop + n_dop) % n_dop);
      Cell& c = cell_at(rb, db);
      c.tail = true;
      c.tail_db = static_cast<float>(value);
    }
  }
  // Every cell's receiver noise drawn at once, in the cells' order (a loop that vectorises); the tail cells
  // draw theirs from `fa` below.
  std::vector<std::uint64_t>& noise_bits = ws.noise_bits;
  noise_bits.clear();
  for (const Cell& c : cells)
    if (!c.tail)
      for (int n = 0; n < kAnt; ++n) noise_bits.push_back(rng.next());
  ws.noise_re.resize(noise_bits.size());
  ws.noise_im.resize(noise_bits.size());
  fast::normal_pairs(noise_bits.data(), static_cast<int>(noise_bits.size()), ws.noise_re.data(), ws.noise_im.data());
  std::size_t noise_at = 0;
  for (Cell& c : cells) {
    float pp = 0.0f, log_sum = 0.0f;
    if (c.tail) {
      // Noise conditioned on its detection value: unit exponential powers at random phases, scaled together.
      float e[kAnt];
      double mean_db = 0.0;
      for (int n = 0; n < kAnt; ++n) mean_db += 10.0 * std::log10(e[n] = static_cast<float>(fa.exponential()));
      const float scale = static_cast<float>(std::pow(10.0, (c.tail_db - mean_db / kAnt) / 10.0));
      for (int n = 0; n < kAnt; ++n) {
        c.x[n] = std::polar(std::sqrt(e[n] * scale), static_cast<float>(2.0 * kPi * fa.uniform()));
        pp += std::norm(c.x[n]);
        log_sum += std::log10(std::norm(c.x[n]) + 1e-12f);
      }
      c.power = pp / kAnt;
      c.signal_power = 10.0f * log_sum / kAnt;
      continue;
    }
    for (int n = 0; n < kAnt; ++n) c.x[n] = mul(c.x[n], calibration_[n]);
    const float* re = ws.noise_re.data() + noise_at;
    const float* im = ws.noise_im.data() + noise_at;
    noise_at += kAnt;
    double product = 1.0;  // of the 12 powers (returns of 1e11 at most): in double's range, and one logarithm
    for (int n = 0; n < kAnt; ++n) {
      c.x[n] += cf(re[n] * noise_sigma, im[n] * noise_sigma);
      const float a2 = std::norm(c.x[n]);
      pp += a2;
      product *= static_cast<double>(a2 + 1e-12f);
    }
    c.power = pp / kAnt;
    if (!(product > 1e-300 && product < 1e300)) {  // past any SNR a scene gives, but never a wrong answer
      double sum = 0.0;
      for (int n = 0; n < kAnt; ++n) sum += std::log10(static_cast<double>(std::norm(c.x[n]) + 1e-12f));
      c.signal_power = static_cast<float>(10.0 * sum / kAnt);
    } else {
      c.signal_power = static_cast<float>(10.0 * std::log10(product) / kAnt);  // detection value [dB]
    }
  }
  mark(&RadarSimTimings::noise_s);
  if (zero_doppler) {
    zero_doppler->range_bin.clear();
    zero_doppler->antennas.clear();
    for (const Cell& c : cells) {
      if (c.doppler_bin != n_dop / 2) continue;
      zero_doppler->range_bin.push_back(c.range_bin);
      std::array<cf, kAnt> x;
      std::copy(c.x, c.x + kAnt, x.begin());
      zero_doppler->antennas.push_back(x);
    }
  }
  // An empty cell holds noise only: E[10 log10 of a unit exponential] = -10 gamma / ln 10 = -2.507 dB.
  constexpr float kNoiseDb = -2.5068f;
  auto detection_db = [&](int rb, int db) -> float {
    if (rb < 0 || rb >= n_range) return kNoiseDb;
    const int idx = cell_index[static_cast<std::size_t>(key(rb, ((db % n_dop) + n_dop) % n_dop))];
    return idx < 0 ? kNoiseDb : cells[static_cast<std::size_t>(idx)].signal_power;
  };

  const double thr_r = cfar_.thr_r, thr_d = cfar_.thr_d;
  const int wr = cfar_.wr, gr = cfar_.gr, wd = cfar_.wd, gd = cfar_.gd, mode_r = cfar_.mode_r;

  struct Candidate {
    RadarDetection det;
    Eigen::Vector3d p_true;
    double range_true = 0.0;
    int range_bin = 0;
  };
  std::vector<Candidate> found;
  // Hann taper over the 8 azimuth elements (the AOP's 4 columns) when sidelobes are switched off (sidelobes near
  // -31 dB).
  const int n_columns = grid_ ? array_.columns : kAz;
  float taper[kAz];
  for (int n = 0; n < kAz; ++n)
    taper[n] = ph.sidelobes ? 1.0f : static_cast<float>(0.5 - 0.5 * std::cos(2 * kPi * (n + 0.5) / n_columns));

  for (const Cell& c : cells) {
    const double cut = c.signal_power;
    if (cut <= kNoiseDb + thr_r) continue;  // cannot pass CFAR against the noise floor
    const int rb = c.range_bin, db = c.doppler_bin;
    // Range CFAR (CASO by default): noise from the lesser of the two windows beside the guard cells.
    double left = 0.0, right = 0.0;
    int nl = 0, nr = 0;
    for (int k = gr + 1; k <= gr + wr; ++k) {
      if (rb - k >= 0) left += detection_db(rb - k, db), ++nl;
      if (rb + k < n_range) right += detection_db(rb + k, db), ++nr;
    }
    const double ml = nl ? left / nl : right / std::max(nr, 1), mr = nr ? right / nr : ml;
    const double noise_db = mode_r == 2 ? std::min(ml, mr) : mode_r == 1 ? std::max(ml, mr) : 0.5 * (ml + mr);
    if (cut <= noise_db + thr_r) continue;
    // Doppler CFAR (cell averaging, cyclic).
    double dsum = 0.0;
    for (int k = gd + 1; k <= gd + wd; ++k) dsum += detection_db(rb, db - k) + detection_db(rb, db + k);
    if (cut <= dsum / (2 * wd) + thr_d) continue;
    // Peak grouping, each pass along its own axis: a local maximum there (ties go to the nearer/lower cell).
    // Without it in range, a return split between two range bins can be detected in both.
    if (cfar_.group_r && (cut <= detection_db(rb - 1, db) || cut < detection_db(rb + 1, db))) continue;
    if (cfar_.group_d && (cut <= detection_db(rb, db - 1) || cut < detection_db(rb, db + 1))) continue;
    // SNR and noise as the chip reports them: against the range-CFAR noise estimate, noise in the
    // floor's scale (0 dB estimate = the thermal floor).
    const double snr_db = cut - noise_db;
    const double noise_level_db = noise_db - kNoiseDb;
    const double range = rb * res - cfg_.range_phase_comp.range_bias_m;  // the chip removes the measured bias
    const int d_signed = db - n_dop / 2;
    const double doppler = d_signed * v_res;
    if (range < cfg_.cfar_range_min_m || range > max_range) continue;
    if (doppler < cfg_.cfar_vel_min_mps || doppler > cfg_.cfar_vel_max_mps) continue;
    // Azimuth: 64-point zero-padded FFT over the 8 azimuth antennas; one or two peaks. The AOP: the same FFT
    // over each row of its grid, its power summed over the rows.
    float mag[kAngleFft];      // squared magnitudes
    cf row_fft[kAngleFft][4];  // the AOP: per azimuth bin, each row's FFT value
    if (grid_) {
      cf g[4][4] = {};
      for (int n = 0; n < kAnt; ++n) {
        const VirtualAntenna& a = array_.antennas[static_cast<std::size_t>(n)];
        g[a.el][a.az] = taper[a.az] * c.x[n];
      }
      for (int k = 0; k < kAngleFft; ++k) {
        mag[k] = 0.0f;
        for (int r = 0; r < array_.rows; ++r) {
          cf acc = 0.0f;
          for (int n = 0; n < array_.columns; ++n) acc += mul(g[r][n], twiddle_[k][n]);
          row_fft[k][r] = acc;
          mag[k] += std::norm(acc);
        }
      }
    } else {
      cf tapered[kAz];
      for (int n = 0; n < kAz; ++n) tapered[n] = taper[n] * c.x[n];
      for (int k = 0; k < kAngleFft; ++k) {
        cf acc = 0.0f;
        for (int n = 0; n < kAz; ++n) acc += mul(tapered[n], twiddle_[k][n]);
        mag[k] = std::norm(acc);
      }
    }
    int peaks[2] = {-1, -1};
    for (int k = 0; k < kAngleFft; ++k) {
      const float m0 = mag[k];
      if (m0 < mag[(k + 1) % kAngleFft] || m0 <= mag[(k + kAngleFft - 1) % kAngleFft]) continue;
      if (peaks[0] < 0 || m0 > mag[peaks[0]]) {
        peaks[1] = peaks[0];
        peaks[0] = k;
      } else if (peaks[1] < 0 || m0 > mag[peaks[1]]) {
        peaks[1] = k;
      }
    }
    const int n_peaks = (cfg_.multi_obj_beamforming && peaks[1] >= 0 &&
                         mag[peaks[1]] > cfg_.multi_obj_threshold * cfg_.multi_obj_threshold * mag[peaks[0]])
                            ? 2
                            : 1;
    for (int pi = 0; pi < n_peaks; ++pi) {
      const int k = peaks[pi];
      const float w = (k < kAngleFft / 2 ? k : k - kAngleFft) * 2.0f / kAngleFft;
      float wz = 0.0f;
      if (grid_) {
        // Elevation: 64-point zero-padded FFT across the rows at the azimuth peak (twiddle_ holds its kernel).
        float best_e = -1.0f;
        for (int m = 0; m < kAngleFft; ++m) {
          cf acc = 0.0f;
          for (int r = 0; r < array_.rows; ++r) acc += mul(row_fft[k][r], twiddle_[m][r]);
          if (std::norm(acc) > best_e)
            best_e = std::norm(acc), wz = (m < kAngleFft / 2 ? m : m - kAngleFft) * 2.0f / kAngleFft;
        }
      } else if (derived_.has_elevation) {
        cf s_az = 0.0f, s_el = 0.0f;
        for (int n = 0; n < kEl; ++n) {
          const cf e = std::polar(1.0f, -static_cast<float>(kPi) * w * (2 + n));
          s_az += mul(c.x[2 + n], e);
          s_el += mul(c.x[kAz + n], e);
        }
        wz = std::arg(s_el * std::conj(s_az)) / static_cast<float>(kPi);
      }
      const double x_ti = range * w, z = range * wz;
      const double y2 = range * range - x_ti * x_ti - z * z;
      if (y2 <= 0.0) continue;
      const double y_ti = std::sqrt(y2);
      const double az_ti = std::atan2(x_ti, y_ti) * 180 / kPi, el = std::atan2(z, std::hypot(x_ti, y_ti)) * 180 / kPi;
      if (az_ti < cfg_.aoa_az_min_deg || az_ti > cfg_.aoa_az_max_deg || el < cfg_.aoa_el_min_deg ||
          el > cfg_.aoa_el_max_deg)
        continue;
      // Truth: the contributor that dominates this angle peak; outside its main lobe it is a sidelobe ghost.
      int best = -1;
      float best_resp = -1.0f, best_dw = 0.0f;
      for (int l = c.first_hit; l >= 0; l = links[static_cast<std::size_t>(l)].next) {
        const int hi = links[static_cast<std::size_t>(l)].hit;
        // |array factor| <= 1 (sines rounded within an ulp or two): one weaker than the best so far cannot win.
        if (hits[hi].amp * 1.000001f <= best_resp) continue;
        const float dw = wrap_w(w - hits[hi].w_x);
        const float resp = hits[hi].amp * array_factor(dw, n_columns);
        if (resp > best_resp) best_resp = resp, best = hi, best_dw = dw;
      }
      Candidate cand;
      cand.det.p_radar = Eigen::Vector3d(y_ti, -x_ti, z);
      cand.det.doppler_mps = doppler;
      cand.det.snr_db = snr_db;
      cand.det.noise_db = config_.noise_floor_db + noise_level_db;
      if (best < 0) {
        // A cell of receiver noise alone (FalseAlarmModel::kCfar): a false alarm, nothing is there.
        cand.det.truth = DetectionTruth{SourceKind::kNoise, -1};
        cand.p_true = cand.det.p_radar;
      } else {
        const Hit& h = hits[best];
        const bool sidelobe = std::fabs(best_dw) > 2.0f / static_cast<float>(n_columns);
        if (sidelobe && !ph.sidelobes) continue;
        cand.det.truth = DetectionTruth{sidelobe ? SourceKind::kSidelobe : h.kind, h.object};
        cand.p_true = h.p_radar.cast<double>();
      }
      cand.range_true = cand.p_true.norm();
      cand.range_bin = rb;
      found.push_back(cand);
    }
  }

  // False alarms: points where nothing is, just above the threshold.
  if (ph.false_alarms && config_.false_alarm_model == FalseAlarmModel::kUniform &&
      config_.false_alarms_per_frame > 0.0) {
    const int n = rng.poisson(config_.false_alarms_per_frame);
    const double thr_db = cfar_.thr_r;
    for (int i = 0; i < n; ++i) {
      const double r_min = std::max(cfg_.cfar_range_min_m, 0.3);
      const int rb = static_cast<int>(std::lround(rng.uniform(r_min, max_range) / res));
      const double range = rb * res - cfg_.range_phase_comp.range_bias_m;
      const double az = rng.uniform(std::max(cfg_.aoa_az_min_deg, -config_.fov_az_deg / 2),
                                    std::min(cfg_.aoa_az_max_deg, config_.fov_az_deg / 2)) *
                        kPi / 180;
      const double el =
          derived_.has_elevation ? rng.uniform(-config_.fov_el_deg / 4, config_.fov_el_deg / 4) * kPi / 180 : 0.0;
      Candidate cand;
      cand.det.p_radar =
          range * Eigen::Vector3d(std::cos(el) * std::cos(az), -std::cos(el) * std::sin(az), std::sin(el));
      cand.det.doppler_mps = (static_cast<int>(rng.uniform() * n_dop) - n_dop / 2) * v_res;
      cand.det.snr_db = thr_db + 3.0 * rng.exponential();  // just above the threshold
      cand.det.noise_db = config_.noise_floor_db;
      cand.det.truth = DetectionTruth{SourceKind::kNoise, -1};
      cand.p_true = cand.det.p_radar;
      cand.range_true = range;
      cand.range_bin = rb;
      found.push_back(cand);
    }
  }

  // The chip (and its UART) emit at most max_points: keep the strongest, then report in range order.
  std::stable_sort(found.begin(), found.end(),
                   [](const Candidate& a, const Candidate& b) { return a.det.snr_db > b.det.snr_db; });
  if (static_cast<int>(found.size()) > config_.max_points) found.resize(static_cast<std::size_t>(config_.max_points));
  std::stable_sort(found.begin(), found.end(),
                   [](const Candidate& a, const Candidate& b) { return a.range_bin < b.range_bin; });
  if (timings) {
    mark(&RadarSimTimings::detection_s);
    timings->returns += static_cast<long>(hits.size());
    timings->cells += static_cast<long>(cells.size());
    ++timings->frames;
  }
  for (const Candidate& c : found) {
    out.scan.detections.push_back(c.det);
    out.p_true_radar.push_back(c.p_true);
    out.range_true_m.push_back(c.range_true);
  }
  return out;
}
