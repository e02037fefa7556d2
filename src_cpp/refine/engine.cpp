// engine.cpp: the scheduler of Definition 4.1 and the rm-* routines of Figures 4 and 7
// (engine.hpp).
#include "refine/engine.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>

#include "delaunay/spatial_sort.hpp"
#include "predicates/constructions.hpp"
#include "refine/quality.hpp"

namespace incremesh {

namespace {
bool in_range(const double* x, int dim) {
  for (int i = 0; i < dim; ++i)
    if (PointStore::check_value(x[i]) != StoreStatus::Ok) return false;
  return true;
}
}  // namespace

Engine::Engine(EngineInput in, EngineOptions opt) : dim_(in.dim), opt_(opt), ps_(in.dim) {
  nin_ = static_cast<int>(in.xyz.size() / static_cast<size_t>(dim_));
  ps_.reserve(4 * nin_ + 64);
  ps_.set_rounded_points(opt_.rounded_points);
  for (int i = 0; i < nin_; ++i) ps_.add_input(&in.xyz[static_cast<size_t>(i) * static_cast<size_t>(dim_)]);
  pending_edges_ = std::move(in.edges);
  pending_facets_ = std::move(in.facets);
  hole_xyz_ = std::move(in.holes);
  regions_ = std::move(in.regions);
}

// ---------------------------------------------------------------------------------------------
// set-up and the driver

void Engine::prepare(bool classify) {
  if (prepared_) return;
  prepared_ = true;
  t0_ = last_progress_ = std::chrono::steady_clock::now();
  if (classify)
    feat_.build(ps_, dim_, nin_, std::move(pending_edges_), std::move(pending_facets_), opt_.small_angle_deg);
  else
    feat_.build_structure(ps_, dim_, nin_, std::move(pending_edges_), std::move(pending_facets_), opt_.small_angle_deg);
}

void Engine::classify_features(const double* xyz, std::vector<std::vector<uint8_t>>* sides) { feat_.classify(xyz, sides); }

void Engine::run() {
  prepare();
  for (int v = 0; v < nin_; ++v) {
    const auto& fs = dim_ == 3 ? feat_.vertex_facets(v) : std::vector<int32_t>();
    vt_.add(v, VertexRole::Input, fs.data(), static_cast<int>(fs.size()));
  }
  em_.init(feat_, nin_);
  auto aux = [&](const double* x) {
    double c[3] = {x[0], dim_ > 1 ? x[1] : 0.0, dim_ > 2 ? x[2] : 0.0};
    const int id = ps_.add_input(c);
    vt_.add(id, VertexRole::Aux, nullptr, 0);
    return id;
  };
  std::vector<int32_t> holes, regions;
  for (size_t h = 0; h + static_cast<size_t>(dim_) <= hole_xyz_.size(); h += static_cast<size_t>(dim_))
    holes.push_back(aux(&hole_xyz_[h]));
  for (const EngineRegion& r : regions_) regions.push_back(aux(r.x));
  if (dim_ == 2) {
    faces_.push_back(std::make_unique<FaceMesh>(0, ps_, PlaneGeometry::planar(ps_), false, feat_, vt_, em_));
    top_face_ = faces_[0].get();
    top_face_->set_holes(holes);
    top_face_->set_regions(regions);
  } else {
    if (ps_.rounded_points()) face_ps_ = std::make_unique<PointStore>(dim_);
    sync_face_store();
    {
      size_t corners = 0;  // about the triangles of the facets' first meshes
      for (const InputFacet& F : feat_.facets())
        for (const auto& poly : F.polygons) corners += poly.size();
      facet_tris_.reserve(corners);
    }
    for (size_t f = 0; f < feat_.facets().size(); ++f) {
      const InputFacet& F = feat_.facets()[f];
      PlaneGeometry g = PlaneGeometry::in_face(face_store(), F.axis, F.sign);
      const double* O = ps_.coords(F.frame[0]);
      if (O[F.axis] == ps_.coords(F.frame[1])[F.axis] && O[F.axis] == ps_.coords(F.frame[2])[F.axis]) g = g.axis_aligned();
      faces_.push_back(std::make_unique<FaceMesh>(static_cast<int>(f), face_store(), g, true, feat_, vt_, em_));
      faces_.back()->set_triangle_table(&facet_tris_);
      std::vector<int32_t> fh;
      for (size_t h = 0; h + 3 <= F.holes.size(); h += 3) {
        fh.push_back(faces_.back()->add_seed(aux(&F.holes[h])));
        sync_face_store();
      }
      faces_.back()->set_holes(fh);
    }
    vol_ = std::make_unique<VolumeMesh>(ps_, feat_, vt_, em_, faces_, facet_tris_);
    vol_->set_seeds(holes, regions);
  }
  face_stuck_.resize(faces_.size());
  face_stuck_reason_.resize(faces_.size());
  for (size_t f = 0; f < faces_.size(); ++f) dirty_faces_.push_back(static_cast<int32_t>(f));
  quality_top_ = opt_.top_radius_edge > 0;
  B2_top_ = quality_top_ ? opt_.top_radius_edge * opt_.top_radius_edge : 1.0;
  quality_face_ = dim_ == 3 && opt_.face_radius_edge > 0;
  B2_face_ = quality_face_ ? opt_.face_radius_edge * opt_.face_radius_edge : 1.0;
  queue_.set_bounds(dim_ == 2 ? B2_top_ : B2_face_, B2_top_);
  st_.vertices[0] = nin_;

  // The input points go in with what they meet kept aside (queue_hits): the policy on small
  // angles decides which of it is queued, and the classification behind it may still be under
  // way on another thread (prepare(false)); nothing is taken off the queue before drain(), and
  // no decision queue_hits makes depends on the meshes' state while only input points are in
  // them (no subsegment is split, no piece is stuck yet), so the queue is the same as if each
  // hit had been queued at once.
  defer_hits_ = true;
  if (dim_ == 3) vol_->set_bulk(true);
  insert_inputs();
  if (dim_ == 3) {
    vol_->set_bulk(false);
    check_inputs();
  }
  std::vector<int32_t>().swap(inserted_);  // (what check_inputs read)
  std::vector<size_t>().swap(inserted_hits_);
  defer_hits_ = false;
  if (input_gate_ && !input_gate_()) {
    stopped_ = true;
    stop_reason_ = "input refused";
    return;
  }
  if (!feat_.classified()) feat_.classify(ps_.coords(0));
  queue_hits(deferred_hits_);
  Hits().swap(deferred_hits_);
  if (dim_ == 2 && (opt_.convex_hull || feat_.edges().empty()) && !stopped_) add_hull_segments();
  refining_ = true;
  drain();
  // The terminator rule (features.hpp) leaves a cell because of the subsegment or facet
  // triangle its circumcentre encroached when it was tried; later splits may have removed that
  // piece. The cells it left are tried again on the mesh as it is now, until a round inserts
  // nothing: every such excuse then holds on the final mesh (the one the harness re-checks).
  // The same rounds certify the bounds: from here on every cell is decided exactly (certify_),
  // and in the first round every triangle and tetrahedron of the domain over a bound is queued
  // again. (The cells created later are decided exactly as they are created, and a cell whose
  // label changes is queued again by the relabelling, so later rounds need not look at all.)
  certify_ = true;
  for (int round = 0; round < 64 && !stopped_; ++round) {
    const int64_t before = steiner_;
    int64_t queued = requeue_terminated();
    if (round == 0 && (dim_ == 2 || quality_face_)) {
      // Every facet triangle of the domain decided again, in chunks of face meshes on one or
      // two threads (bad_triangle reads only), then the bad ones queued in order.
      const int64_t pushes = queue_.pushes();
      constexpr size_t kChunk = 256;
      const size_t chunks = (faces_.size() + kChunk - 1) / kChunk;
      struct Bad {
        int32_t face, t;
        double key;
      };
      std::vector<std::vector<Bad>> bad(chunks);
      both(chunks, [&](size_t c, int) {
        for (size_t f = c * kChunk; f < std::min(faces_.size(), (c + 1) * kChunk); ++f) {
          const FaceMesh& fm = *faces_[f];
          if (!fm.initialized()) continue;
          for (int t = 0; t < fm.tri().num_slots(); ++t) {
            double key;
            if (fm.tri().is_alive(t) && !fm.tri().is_ghost(t) && fm.label(t) >= 0 && bad_triangle(fm, t, &key, false) != 0)
              bad[c].push_back({static_cast<int32_t>(f), t, key});
          }
        }
      });
      for (const auto& list : bad)
        for (const Bad& b : list) push_triangle_job(b.face, b.t, b.key);
      queued += queue_.pushes() - pushes;
    }
    if (round == 0 && dim_ == 3 && vol_ && vol_->initialized()) {
      // Every tetrahedron of the domain decided again (exactly: certify_).
      const int64_t pushes = queue_.pushes();
      push_domain_tets();
      queued += queue_.pushes() - pushes;
    }
    if (queued == 0) break;
    drain();
    if (steiner_ == before) break;
  }
  if (!stopped_) {
    // Honesty: a run that says complete conforms. Missing pieces would mean a conformity job
    // that could not be done (its point not representable in doubles): say so.
    const int64_t missing = count_missing();
    if (missing > 0) {
      stopped_ = true;
      stop_reason_ = "not_conforming";
      st_.missing_pieces = missing;
    }
  }
  for (int round = 0; round < 3 && dim_ == 3 && vol_->initialized() && vol_->marked(); ++round) {
    // The labels were kept up to date cavity by cavity; the domain returned is decided once
    // more from scratch on the final facets (Section 6's marking). Tetrahedra whose label
    // that changes are counted (stats: final_relabels), and refined if they are now inside
    // and over a bound (a few rounds at most; a budget stop ends it).
    const Triangulation3D& T = vol_->tri();
    std::vector<int32_t> before(static_cast<size_t>(T.num_slots()));
    for (int32_t t = 0; t < T.num_slots(); ++t) before[static_cast<size_t>(t)] = T.is_finite(t) ? vol_->label(t) : -1;
    {  // (each mesh's own labels: in chunks, on one or two threads)
      constexpr size_t kChunk = 256;
      both((faces_.size() + kChunk - 1) / kChunk, [&](size_t c, int) {
        for (size_t f = c * kChunk; f < std::min(faces_.size(), (c + 1) * kChunk); ++f)
          if (faces_[f]->initialized()) faces_[f]->remark();
      });
    }
    dirty_faces_.clear();
    vol_->mark();
    int64_t changed = 0;
    for (int32_t t = 0; t < T.num_slots(); ++t)
      if (T.is_finite(t) && (before[static_cast<size_t>(t)] >= 0) != (vol_->label(t) >= 0)) ++changed;
    st_.final_relabels += changed;
    if (changed == 0 || stopped_) break;
    push_domain_tets();
    drain();
  }
  if (stopped_ && dim_ == 3 && vol_->initialized() && !vol_->marked()) {
    // A budget ran out before the volume was first marked (Section 6): mark it now if the mesh
    // conforms, so the partial mesh still has its domain's tetrahedra (and no others).
    for (const auto& fm : faces_)
      if (fm->initialized()) fm->remark();
    dirty_faces_.clear();
    if (count_missing() == 0) vol_->mark();
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  st_.seconds_refining = total - st_.seconds_conforming;
  for (const auto& fm : faces_) st_.remarks += fm->remarks();
  if (vol_) st_.remarks += vol_->remarks();
  certify_ = true;  // a run stopped before the certification pass reports its cells exactly too
  // A run that completed decided every final cell of the top dimension exactly in the
  // certification rounds (those of the first round, the ones created or relabelled later as
  // they came), and every one over a bound was then taken off the queue and left: it is in
  // left_top_. The listing decides only those again. A stopped run decides every cell when it
  // is listed.
  if (!stopped_ && (dim_ == 2 ? top_face_->initialized() : vol_ && vol_->initialized() && vol_->marked())) {
    std::sort(left_top_.begin(), left_top_.end());
    left_top_.erase(std::unique(left_top_.begin(), left_top_.end()), left_top_.end());
    left_complete_ = true;
  }
  if (opt_.self_check) run_self_check();
}

// Every input vertex, in one fixed order (BRIO along a Hilbert curve), into every mesh
// holding it (Definition 4.1: input points first).
void Engine::insert_inputs() {
  std::vector<double> xyz(static_cast<size_t>(nin_) * static_cast<size_t>(dim_));
  for (int v = 0; v < nin_; ++v)
    for (int k = 0; k < dim_; ++k) xyz[static_cast<size_t>(v) * static_cast<size_t>(dim_) + static_cast<size_t>(k)] = ps_.coords(v)[k];
  const std::vector<int32_t> order = brio_order(xyz.data(), nin_, dim_, 0);
  if (dim_ == 3 && ps_.size() > 0) {
    // While only input points are in the volume mesh (its cavities are largest then: every
    // point lies on the surface), its predicates may use the static filters: the promise
    // covers every point in the store now (the inputs and the hole and region seeds that
    // point location may see) and is withdrawn before the first Steiner point.
    const int n = ps_.size();
    vol_->tri().set_static_filter_extent(coordinate_extent(ps_.coords(0), n), common_power_of_two(ps_.coords(0), 3 * n));
  }
  inserted_.clear();
  inserted_hits_.clear();
  if (dim_ == 3 && beside_ && vol_->bulk()) {
    insert_inputs_beside(order);
  } else {
    for (const int32_t v : order) {
      if ((++ops_ & 255) == 0 && over_budget()) break;
      insert_everywhere(v, -1);
      inserted_.push_back(v);
      inserted_hits_.push_back(deferred_hits_.size());
    }
  }
  if (dim_ == 3) {
    vol_->tri().clear_static_filter();
    // From here on the static filters serve the predicates on explicit points in the input's
    // bounding box (the volume points of the refinement, mostly), each point checked.
    if (nin_ > 0) vol_->tri().set_box_filter(ps_.coords(0), nin_);
  }
}

// The input points into the face meshes on the second thread and into the volume mesh on this
// one, each side in the order given. The result is insert_everywhere's for each point in turn:
// the volume mesh in bulk (VolumeMesh::set_bulk) reads nothing of the face meshes (its find,
// start and commit return before the constraint steps) and no face mesh reads the volume's
// state, the input points add nothing to the store, and each side keeps what it writes apart
// (the face meshes: their own state, their local ids in the vertex table, the facet triangle
// table, hits_, deferred_hits_ and inserted_hits_; the volume: its triangulation, in_top, and
// an InsertCtx for what it meets). What the volume meets (nothing, in bulk) follows each point's
// face hits, as in insert_everywhere. A budget stop on this thread stops the other at the same
// point (or, where that one went further, this one inserts up to it: both meshes hold the same
// points).
void Engine::insert_inputs_beside(const std::vector<int32_t>& order) {
  const size_t total = order.size();
  std::atomic<size_t> limit{total};
  size_t nvol = 0, nface = 0;
  InsertCtx ctx;
  std::vector<size_t> vol_ends;  // ctx.met.size() after each point
  vol_ends.reserve(total);
  auto volume = [&](size_t i) {
    add_point(*vol_, order[i], Mode::Force, Triangulation3D::NO_TET, &ctx);
    vol_ends.push_back(ctx.met.size());
  };
  auto faces = [&](size_t i) {
    insert_into_faces(order[i], -1);
    inserted_hits_.push_back(deferred_hits_.size());
  };
  in_parallel(
      [&] {
        for (; nvol < total; ++nvol) {
          if ((++ops_ & 255) == 0 && over_budget()) {
            limit.store(nvol, std::memory_order_relaxed);
            break;
          }
          volume(nvol);
        }
      },
      [&] {
        for (; nface < limit.load(std::memory_order_relaxed); ++nface) faces(nface);
      });
  const size_t n = std::max(nvol, nface);
  for (; nface < n; ++nface) faces(nface);
  for (; nvol < n; ++nvol) volume(nvol);
  inserted_.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n));
  st_.duplicates += ctx.duplicates;
  if (ctx.met.empty()) return;
  Hits merged;
  merged.reserve(deferred_hits_.size() + ctx.met.size());
  for (size_t i = 0, f = 0, v = 0; i < n; ++i) {
    merged.insert(merged.end(), deferred_hits_.begin() + static_cast<std::ptrdiff_t>(f),
                  deferred_hits_.begin() + static_cast<std::ptrdiff_t>(inserted_hits_[i]));
    merged.insert(merged.end(), ctx.met.begin() + static_cast<std::ptrdiff_t>(v),
                  ctx.met.begin() + static_cast<std::ptrdiff_t>(vol_ends[i]));
    f = inserted_hits_[i];
    v = vol_ends[i];
    inserted_hits_[i] = merged.size();
  }
  deferred_hits_.swap(merged);
}

void Engine::both(size_t chunks, const std::function<void(size_t chunk, int thread)>& on_chunk) const {
  std::atomic<size_t> next{0};
  auto work = [&](int thread) {
    for (size_t c; (c = next.fetch_add(1, std::memory_order_relaxed)) < chunks;) on_chunk(c, thread);
  };
  if (chunks > 1) in_parallel([&] { work(0); }, [&] { work(1); });
  else work(0);
}

void Engine::in_parallel(const std::function<void()>& here, const std::function<void()>& there) const {
  struct Helper {
    PredStats aside[static_cast<int>(Pred::Count)];
    std::exception_ptr error;
    std::function<void()> wait;
    ~Helper() {  // (however this scope is left, the second thread is done before its data goes)
      if (wait) wait();
    }
  } helper;
  bool started = false;
  if (beside_) {
    helper.wait = beside_([&] {
      count_pred_stats_aside(helper.aside);
      try {
        there();
      } catch (...) {
        helper.error = std::current_exception();
      }
      count_pred_stats_aside(nullptr);
    });
    started = true;
  }
  here();
  if (!started) {
    there();
    return;
  }
  if (helper.wait) {  // (empty: the task ran at once, on this thread)
    helper.wait();
    helper.wait = nullptr;
  }
  add_pred_stats(helper.aside);
  if (helper.error) std::rethrow_exception(helper.error);
}

// Steps 5-8 of add-point3d (Figure 6) for the input points, once, after their bulk insertion
// into the volume (VolumeMesh::set_bulk): every subsegment and every facet triangle not known
// to be "out" is checked on the Delaunay mesh of the input points, missing or encroached
// (check_subsegment, check_facet: a piece that is a face of a Delaunay mesh is encroached iff
// a vertex of a tetrahedron on it is, since the empty circumspheres of those tetrahedra cover
// its diametral ball otherwise), each looked up in one index of the mesh (index_pieces).
// Each piece is checked at the input point
// inserted last of its vertices, in the insertion order, and its hits follow those the face
// meshes met at that point: the queue gets what the mesh of the inputs needs, in the order
// (and locality) of the insertion. The incremental steps would also queue pieces that were
// missing or encroached only on the way, each cut later for nothing. (The face meshes are not
// labelled yet: that waits until their subsegments are all present, prepare_level, which then
// checks their "in" triangles again; labelled now, a face whose boundary edge is missing from
// its 2D mesh would be flooded across it.)
void Engine::check_inputs() {
  Hits raw;
  raw.swap(deferred_hits_);
  std::vector<int32_t> rank(static_cast<size_t>(nin_), -1);
  for (size_t i = 0; i < inserted_.size(); ++i) rank[static_cast<size_t>(inserted_[i])] = static_cast<int32_t>(i);
  // an input point inserted before v, or a point that is not an input (no piece has one yet)
  auto before = [&](int w, int32_t rv) { return w >= nin_ || rank[static_cast<size_t>(w)] < rv; };
  VolumeMesh::PieceIndex ix;  // (the mesh does not change while its pieces are checked)
  if (vol_->initialized()) index_pieces(&ix, true);
  // The pieces whose last input point is the i-th inserted: its subsegments and facet
  // triangles, checked against the mesh (read only: the index spares the star searches).
  auto check = [&](size_t i, std::vector<int32_t>* tris, Hits* hits) {
    const int v = inserted_[i];
    const int32_t rv = static_cast<int32_t>(i);
    for (const int id : em_.at(v)) {
      const SubSeg& s = em_.sub(id);
      if (before(s.a == v ? s.b : s.a, rv)) vol_->check_subsegment(id, ix, hits);
    }
    const FaceRef* r = vt_.faces(v);
    for (int k = 0, nf = vt_.nfaces(v); k < nf; ++k) {
      const FaceMesh& fm = *faces_[static_cast<size_t>(r[k].face)];
      if (!fm.initialized()) continue;
      tris->clear();
      fm.triangles_at(v, tris);
      for (const int32_t t : *tris) {
        if (fm.label(t) == LABEL_OUT) continue;
        bool last = true;
        for (int j = 0; j < 3 && last; ++j) {
          const int w = fm.store_of(fm.tri().vertex(t, j));
          last = w == v || before(w, rv);
        }
        if (last) vol_->check_facet(r[k].face, t, ix, hits);
      }
    }
  };
  // Chunks of points, taken in turn by this thread and, if there is one, the second; each
  // chunk's hits in a list of its own, read in the points' order below: the same hits in the
  // same order whoever checked what.
  const size_t n = vol_->initialized() ? inserted_.size() : 0;
  constexpr size_t kChunk = 64;
  const size_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<Hits> chunk_hits(chunks);
  std::vector<uint32_t> ends(n);  // the end of point i's hits in its chunk's list
  std::vector<int32_t> tris[2];   // per thread
  both(chunks, [&](size_t c, int thread) {
    Hits& h = chunk_hits[c];
    for (size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
      check(i, &tris[thread], &h);
      ends[i] = static_cast<uint32_t>(h.size());
    }
  });
  size_t total = raw.size();
  for (const Hits& h : chunk_hits) total += h.size();
  deferred_hits_.reserve(total + total / 4);
  size_t from = 0;
  for (size_t i = 0; i < inserted_.size(); ++i) {
    deferred_hits_.insert(deferred_hits_.end(), raw.begin() + static_cast<std::ptrdiff_t>(from),
                          raw.begin() + static_cast<std::ptrdiff_t>(inserted_hits_[i]));
    from = inserted_hits_[i];
    if (i >= n) continue;
    const Hits& h = chunk_hits[i / kChunk];
    const uint32_t b = i % kChunk == 0 ? 0 : ends[i - 1];
    deferred_hits_.insert(deferred_hits_.end(), h.begin() + b, h.begin() + ends[i]);
  }
  deferred_hits_.insert(deferred_hits_.end(), raw.begin() + static_cast<std::ptrdiff_t>(from), raw.end());
}

// Section 6: the point goes into the meshes of every polytope holding it, by increasing
// dimension (its edge's 1D mesh already has it), in one step, so that every mesh sees the
// common points in the same order.
void Engine::insert_everywhere(int p, int hint_vertex) {
  insert_into_faces(p, hint_vertex);
  if (dim_ == 2) {
    add_point(*top_face_, p, Mode::Force, hint_vertex);
    vt_.set_in_top(p);
  } else {
    add_point(*vol_, p, Mode::Force, hint_vertex >= 0 ? vol_->tet_at(hint_vertex) : Triangulation3D::NO_TET);
  }
}

void Engine::insert_into_faces(int p, int hint_vertex) {
  int32_t faces[64];
  int nf = 0;
  for (int k = 0, n = vt_.nfaces(p); k < n && nf < 64; ++k) faces[nf++] = vt_.faces(p)[k].face;
  for (int k = 0; k < nf; ++k) add_point(*faces_[static_cast<size_t>(faces[k])], p, Mode::Force, hint_vertex);
}

// add-point (Figure 2 for face meshes, Figure 6 for the volume): one routine for Force and
// Provisional, for every mesh.
template <class M>
Engine::Added Engine::add_point(M& mesh, int p, Mode mode, int hint, InsertCtx* ctx) {
  Hits& hits = ctx ? ctx->scratch : hits_;
  auto meet = [&](const Hits& h) {  // queue_hits, or kept in ctx
    if (ctx) ctx->met.insert(ctx->met.end(), h.begin(), h.end());
    else queue_hits(h);
  };
  hits.clear();
  const CavityStatus cs = mesh.find(p, hint, &hits);
  if (cs == CavityStatus::NotInitialized) {  // fewer points than a first simplex needs
    if (mesh.buffer(p)) {
      hits.clear();
      const std::vector<int32_t> rest = mesh.start(&hits);
      meet(hits);
      for (const int32_t q : rest) add_point(mesh, q, Mode::Force, -1, ctx);
    }
    return Added::Waiting;
  }
  if (cs == CavityStatus::Duplicate) {
    mesh.abandon();
    ++(ctx ? ctx->duplicates : st_.duplicates);
    return Added::Duplicate;
  }
  if (mode == Mode::Provisional && provisional_cell_ >= 0 && !mesh.tri().in_cavity(provisional_cell_)) {
    mesh.abandon();
    return Added::Misplaced;
  }
  if (mode == Mode::Provisional && !hits.empty()) {
    mesh.abandon();
    return Added::Rejected;  // hits_ tells the caller what to do first
  }
  meet(hits);  // Force: the deleted and encroached simplices wait for annihilation
  hits.clear();
  mesh.commit(&hits);
  meet(hits);
  after_commit(mesh);
  return Added::Inserted;
}

template <>
void Engine::after_commit(FaceMesh& fm) {
  if (fm.needs_remark() && std::find(dirty_faces_.begin(), dirty_faces_.end(), fm.index()) == dirty_faces_.end())
    dirty_faces_.push_back(fm.index());
  if (!refining_ || !fm.marked()) return;
  if (dim_ == 3 && !quality_face_) return;
  for (const int32_t n : fm.created())
    if (!fm.tri().is_ghost(n) && fm.label(n) >= 0) push_triangle(fm.index(), n);
}

template <>
void Engine::after_commit(VolumeMesh& vm) {
  if (!vm.marked()) return;
  for (const int32_t n : vm.created())
    if (vm.tri().is_finite(n) && vm.label(n) >= 0) push_tet(n);
}

// Queue what an insertion met (Force), or what a rejected Provisional point encroached.
// Returns how many jobs were queued.
int Engine::queue_hits(const Hits& hits) {
  if (defer_hits_) {
    deferred_hits_.insert(deferred_hits_.end(), hits.begin(), hits.end());
    return 0;
  }
  int n = 0;
  for (const Hit& h : hits) {
    if (h.dim == 1) {
      if (!em_.alive(h.slot) || em_.unsplittable(h.slot)) continue;
      if (h.by >= 0 && feat_.excused_segment_encroachment(vt_, em_.sub(h.slot).edge, h.by)) {
        ++st_.excused_encroachments;
        continue;
      }
      queue_.push_subsegment(h.slot);
      ++n;
    } else {
      if (h.by >= 0 && feat_.excused_encroachment(vt_, h.mesh, h.by)) {
        ++st_.excused_encroachments;
        continue;
      }
      const auto& stuck = face_stuck_[static_cast<size_t>(h.mesh)];
      if (static_cast<size_t>(h.slot) < stuck.size() && stuck[static_cast<size_t>(h.slot)] == h.gen + 1) continue;
      CellJob j;
      j.key = BucketQueue::TOP;
      j.mesh = h.mesh;
      j.slot = h.slot;
      j.gen = h.gen;
      queue_.push_cell(2, j);
      ++n;
    }
  }
  return n;
}

// A Provisional point was rejected (the paper's exception, Figures 4 and 7): queue the one
// simplex it returns, the lowest-dimensional one it met first (a subsegment before a facet).
// Only if that one cannot be queued (unsplittable, excused) the next is tried. Returns the
// number queued (0 or 1), or -1 when a subsegment or facet triangle it encroaches is protected
// by a small input angle and short against the cell of the n points `cell` (features.hpp: the
// cell is then left as it is; n = 0: a cell that is never excused).
int Engine::queue_rejection(const int32_t* cell, int n) {
  // The terminator rule (features.hpp), decided exactly: the piece is short against the cell
  // when it is short against each of the cell's edges (so against the shortest).
  PointDef C[4];
  for (int i = 0; i < n; ++i) C[i] = ps_.def(cell[i]);
  auto short_against_cell = [&](auto&& short_against) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (!short_against(C[i], C[j])) return false;
    return true;
  };
  for (const Hit& h : hits_) {
    if (n == 0) break;
    if (h.dim == 2) {
      // The same rule for a facet triangle of a facet meeting another feature at a small angle
      // (a small dihedral): its circumcentre would make edges of about its circumradius R;
      // short: R < the cell's shortest edge.
      if (!feat_.facet_in_small_pair(h.mesh)) continue;
      const FaceMesh& fm = *faces_[static_cast<size_t>(h.mesh)];
      const Triangulation2D& T = fm.tri();
      if (!T.is_alive(h.slot) || T.is_ghost(h.slot) || T.generation(h.slot) != h.gen) continue;
      const PointDef P[3] = {ps_.def(fm.store_of(T.vertex(h.slot, 0))), ps_.def(fm.store_of(T.vertex(h.slot, 1))),
                             ps_.def(fm.store_of(T.vertex(h.slot, 2)))};
      if (short_against_cell([&](const PointDef& x, const PointDef& y) { return circumradius_below(P[0], P[1], P[2], x, y) > 0; }))
        return -1;
      continue;
    }
    if (h.dim != 1 || !em_.alive(h.slot) || !feat_.edge_in_small_pair(em_.sub(h.slot).edge)) continue;
    // A subsegment of length l is short when 3 l / 4 < s: 16 s^2 - 9 l^2 > 0.
    const PointDef A = ps_.def(em_.sub(h.slot).a), B = ps_.def(em_.sub(h.slot).b);
    if (short_against_cell([&](const PointDef& x, const PointDef& y) { return longer_than(dim_, x, y, 16.0, A, B, 9.0) > 0; }))
      return -1;
  }
  for (const int dim : {1, 2})
    for (const Hit& h : hits_) {
      if (h.dim != dim) continue;
      one_hit_.assign(1, h);
      if (queue_hits(one_hit_) > 0) return 1;
    }
  return 0;
}

// Forget the terminator's verdicts (stuck reason 1) on live cells and queue those cells again.
// Returns the number queued.
int64_t Engine::requeue_terminated() {
  int64_t n = 0;
  for (size_t f = 0; f < faces_.size(); ++f) {
    const FaceMesh& fm = *faces_[f];
    if (!fm.initialized()) continue;
    const Triangulation2D& T = fm.tri();
    auto& stuck = face_stuck_[f];
    const auto& why = face_stuck_reason_[f];
    for (size_t t = 0; t < stuck.size(); ++t) {
      const int s = static_cast<int>(t);
      if (why[t] != 1 || stuck[t] == 0 || !T.is_alive(s) || T.is_ghost(s) || stuck[t] != T.generation(s) + 1) continue;
      stuck[t] = 0;
      if (fm.label(s) < 0) continue;
      push_triangle(static_cast<int>(f), s);
      ++n;
    }
  }
  if (dim_ == 3 && vol_ && vol_->initialized()) {
    const Triangulation3D& T = vol_->tri();
    for (size_t t = 0; t < tet_stuck_.size(); ++t) {
      const int32_t s = static_cast<int32_t>(t);
      if (tet_stuck_reason_[t] != 1 || tet_stuck_[t] == 0 || !T.is_finite(s) || tet_stuck_[t] != T.generation(s) + 1) continue;
      tet_stuck_[t] = 0;
      if (vol_->label(s) < 0) continue;
      push_tet(s);
      ++n;
    }
  }
  st_.terminator_rechecks += n;
  return n;
}

void Engine::drain() {
  bool conforming_timed = false;
  for (;;) {
    if (over_budget()) return;
    int level = queue_.lowest();
    if (level != 1 && prepare_level(level)) continue;
    level = queue_.lowest();
    if (!conforming_timed && (level == 0 || level == dim_) && queue_.empty_below(dim_)) {
      // The mesh conforms for the first time: the rest is quality refinement.
      st_.seconds_conforming = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
      conforming_timed = true;
    }
    if (level == 0) return;
    ++ops_;
    if (level == 1) {
      split_job(queue_.pop_subsegment());
    } else if (level == 2) {
      const CellJob job = queue_.pop_cell(2);
      rm_tri(job);
      const Triangulation2D& T = faces_[static_cast<size_t>(job.mesh)]->tri();
      if (certify_ && dim_ == 2 && T.is_alive(job.slot) && T.generation(job.slot) == job.gen) left_top_.push_back(job.slot);
    } else {
      const CellJob job = queue_.pop_cell(3);
      rm_tet(job);
      // Certification: a cell taken off the queue that is still there afterwards (left over a
      // bound, or within it after all) is remembered for the listing (unrefined_reason_top).
      if (certify_ && vol_->tri().is_finite(job.slot) && vol_->tri().generation(job.slot) == job.gen)
        left_top_.push_back(job.slot);
    }
  }
}

// Section 6: before the jobs of a level are taken, the lower levels are drained, so the 2D
// meshes can be marked (their subsegments are all present) and, once the facets are drained
// too, the volume. Returns true when it queued work.
bool Engine::prepare_level(int level) {
  const int64_t before = queue_.pushes();
  if (!dirty_faces_.empty()) {
    std::vector<int32_t> dirty;
    dirty.swap(dirty_faces_);
    std::sort(dirty.begin(), dirty.end());
    // Each mesh's labels decided again (a mesh's own), then, in 3D, every "in" facet triangle
    // checked against the volume mesh (it must be, and stay, in it): the relabelling writes
    // only the mesh's own labels and the checks read only the mesh's own triangles and the
    // volume mesh, so for many meshes in chunks on one or two threads (each with its own
    // star-search scratch), the hits kept per mesh; then, mesh by mesh in order, the hits
    // queued and the triangles pushed. The same queue as taking the meshes one by one: the
    // checks read neither the queue nor another mesh's labels.
    const bool check3 = dim_ == 3 && vol_->initialized();
    if (!check3)
      for (const int32_t f : dirty)
        if (faces_[static_cast<size_t>(f)]->initialized()) faces_[static_cast<size_t>(f)]->remark();
    std::vector<Hits> found(check3 ? dirty.size() : 0);
    if (check3) {
      constexpr size_t kChunk = 64;
      const size_t chunks = (dirty.size() + kChunk - 1) / kChunk;
      auto check_chunk = [&](size_t c, Triangulation3D::StarScratch* scratch) {
        for (size_t k = c * kChunk; k < std::min(dirty.size(), (c + 1) * kChunk); ++k) {
          const int32_t f = dirty[k];
          FaceMesh& fm = *faces_[static_cast<size_t>(f)];
          if (!fm.initialized()) continue;
          fm.remark();
          for (int t = 0; t < fm.tri().num_slots(); ++t)
            if (fm.tri().is_alive(t) && !fm.tri().is_ghost(t) && fm.label(t) >= 0)
              vol_->check_facet(f, t, &found[k], scratch);
        }
      };
      if (chunks >= 8) {  // (a second thread only where its share pays for the handing over)
        Triangulation3D::StarScratch scratch[2];  // per thread
        both(chunks, [&](size_t c, int thread) { check_chunk(c, &scratch[thread]); });
      } else {
        for (size_t c = 0; c < chunks; ++c) check_chunk(c, nullptr);  // (the triangulation's own scratch)
      }
    }
    for (size_t k = 0; k < dirty.size(); ++k) {
      const int32_t f = dirty[k];
      FaceMesh& fm = *faces_[static_cast<size_t>(f)];
      if (!fm.initialized()) continue;
      if (check3) queue_hits(found[k]);
      if (refining_ && (dim_ == 2 || quality_face_))
        for (int t = 0; t < fm.tri().num_slots(); ++t)
          if (fm.tri().is_alive(t) && !fm.tri().is_ghost(t) && fm.label(t) >= 0) push_triangle(f, t);
    }
  }
  if (dim_ == 3 && level != 2 && queue_.lowest() != 1 && queue_.lowest() != 2 && vol_->initialized() && refining_) {
    if (!vol_->marked()) {
      vol_->mark();
      push_domain_tets();
    } else if (vol_->has_unknown()) {
      scratch_.clear();
      vol_->relabel(&scratch_);
      for (const int32_t t : scratch_)
        if (vol_->tri().is_finite(t) && vol_->label(t) >= 0) push_tet(t);
    }
  }
  return queue_.pushes() != before;
}

void Engine::truncate_store(int n) {
  ps_.truncate(n);
  if (face_ps_) face_ps_->truncate(n);
  vt_.truncate(n);
  feat_.forget_vertices_from(n);
}

void Engine::sync_face_store() {
  if (!face_ps_) return;
  for (int i = face_ps_->size(); i < ps_.size(); ++i) {
    int a, b, c;
    double s, t;
    switch (ps_.kind(i)) {
      case PointKind::Input: face_ps_->add_input(ps_.coords(i)); break;
      case PointKind::Volume: face_ps_->add_volume_point(ps_.coords(i)); break;
      case PointKind::Segment:
        ps_.segment_def(i, &a, &b, &s);
        face_ps_->add_segment_point(a, b, s);
        break;
      case PointKind::Face:
        ps_.face_def(i, &a, &b, &c, &s, &t);
        face_ps_->add_face_point(a, b, c, s, t);
        break;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// level 1: subsegments

void Engine::split_job(int sub) {
  if (!em_.alive(sub)) {
    ++st_.queue_stale;
    return;
  }
  const SubSeg s = em_.sub(sub);
  const int p = em_.split(sub, ps_, vt_);
  if (p < 0) return;  // unsplittable in doubles: counted by the edge meshes
  sync_face_store();
  ++steiner_;
  ++st_.vertices[1];
  for (const int32_t f : feat_.edges()[static_cast<size_t>(s.edge)].facets)
    faces_[static_cast<size_t>(f)]->unset_constraint(s.a, s.b);
  if (top_face_ != nullptr) top_face_->unset_constraint(s.a, s.b);
  insert_everywhere(p, s.a);
}

// ---------------------------------------------------------------------------------------------
// level 2: rm-tri (Figure 4)

Attempt Engine::rm_tri(const CellJob& job) {
  FaceMesh& fm = *faces_[static_cast<size_t>(job.mesh)];
  const Triangulation2D& T = fm.tri();
  const int t = job.slot;
  auto& stuck = face_stuck_[static_cast<size_t>(job.mesh)];
  auto& stuck_why = face_stuck_reason_[static_cast<size_t>(job.mesh)];
  if (!T.is_alive(t) || T.generation(t) != job.gen || T.is_ghost(t) || fm.label(t) < 0 ||
      (static_cast<size_t>(t) < stuck.size() && stuck[static_cast<size_t>(t)] == job.gen + 1)) {
    ++st_.queue_stale;
    return Attempt::Stale;
  }
  auto mark_stuck = [&](int8_t why) {
    if (stuck.size() <= static_cast<size_t>(t)) {
      stuck.resize(static_cast<size_t>(T.num_slots()), 0);
      stuck_why.resize(static_cast<size_t>(T.num_slots()), 0);
    }
    stuck[static_cast<size_t>(t)] = job.gen + 1;
    stuck_why[static_cast<size_t>(t)] = why;
  };
  const bool conformity = job.key >= BucketQueue::TOP;
  int bad = 0;
  if (!conformity) {
    double key;
    bad = bad_triangle(fm, t, &key, true);
    if (bad == 0) {
      ++st_.queue_stale;
      return Attempt::Stale;
    }
    if (bad == 1 && shortest_edge_excused_tri(fm, t)) {
      ++st_.excused_cells;
      return Attempt::Excused;
    }
  }
  if (over_budget()) return Attempt::Budget;
  const int hint = fm.store_of(T.vertex(t, 0));
  const int p = face_circumcentre(job.mesh, t);
  if (p < 0) {
    mark_stuck(2);
    return Attempt::Unrepresentable;
  }
  ++st_.provisional_attempts[2];
  const Added r = add_point(fm, p, Mode::Provisional, hint);
  if (r == Added::Inserted) {
    ++steiner_;
    ++st_.vertices[dim_ == 2 ? 3 : 2];
    if (dim_ == 2) vt_.set_in_top(p);
    else add_point(*vol_, p, Mode::Force, vol_->tet_at(hint));  // Section 6: then into the volume
    return Attempt::Inserted;
  }
  if (r == Added::Rejected) {
    ++st_.provisional_rejections[2];
    // Conformity and size are never traded: a facet missing from the 3D mesh, or a triangle
    // over its region's area bound, is refined regardless of small input angles (only the
    // radius-edge bound is excused there).
    const int32_t tv[3] = {fm.store_of(T.vertex(t, 0)), fm.store_of(T.vertex(t, 1)), fm.store_of(T.vertex(t, 2))};
    const int queued = queue_rejection(tv, conformity || (bad & 2) ? 0 : 3);  // size, conformity: never excused
    truncate_store(p);
    if (queued < 0) {
      mark_stuck(1);
      ++st_.excused_cells;
      return Attempt::Excused;
    }
    if (queued == 0) {
      mark_stuck(2);
      return Attempt::Unrepresentable;
    }
    queue_.push_cell(2, job);  // postponed until the subsegments are annihilated
    return Attempt::Deferred;
  }
  truncate_store(p);  // rounds onto an existing vertex
  mark_stuck(2);
  return Attempt::Unrepresentable;
}

// The circumcentre of triangle t of face mesh `face`, as a new store point: in 3D a FacePoint
// of the facet's frame (exactly on the facet's plane); in 2D a free point (rounded doubles),
// or Ungor's off-centre. -1 when it is not representable.
int Engine::face_circumcentre(int face, int t) {
  const FaceMesh& fm = *faces_[static_cast<size_t>(face)];
  const int a = fm.store_of(fm.tri().vertex(t, 0)), b = fm.store_of(fm.tri().vertex(t, 1));
  const int c = fm.store_of(fm.tri().vertex(t, 2));
  if (dim_ == 2) {
    const double* A = ps_.coords(a);
    const double* B = ps_.coords(b);
    const double* C = ps_.coords(c);
    const double bx = B[0] - A[0], by = B[1] - A[1], cx = C[0] - A[0], cy = C[1] - A[1];
    const double d = 2.0 * (bx * cy - by * cx);
    const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    double cc[2] = {A[0] + (cy * b2 - by * c2) / d, A[1] + (bx * c2 - cx * b2) / d};
    if (opt_.offcenters && quality_top_) offcenter(fm, t, cc);
    if (!in_range(cc, 2)) return -1;
    const int p = ps_.add_volume_point(cc);
    sync_face_store();
    vt_.add(p, VertexRole::Volume, nullptr, 0);
    return p;
  }
  const InputFacet& F = feat_.facets()[static_cast<size_t>(face)];
  double u = 0, v = 0, err = 0;
  const PointStore& fs = face_store();  // the facet's mesh's own (exact) points
  if (!facet_circumcenter(fs.def(a), fs.def(b), fs.def(c), ps_.coords(F.frame[0]), ps_.coords(F.frame[1]),
                          ps_.coords(F.frame[2]), &u, &v, &err))
    return -1;
  if (PointStore::check_value(u) != StoreStatus::Ok || PointStore::check_value(v) != StoreStatus::Ok) return -1;
  const int p = ps_.add_face_point(F.frame[0], F.frame[1], F.frame[2], u, v);
  sync_face_store();
  if (p < 0) return -1;
  const int32_t f = face;
  vt_.add(p, VertexRole::Face, &f, 1);
  vt_.set_face(p, face);
  if (!in_range(ps_.coords(p), 3)) {
    truncate_store(p);
    return -1;
  }
  return p;
}

// Ungor's off-centre (as in Triangle's -q): on the bisector of the shortest edge pq, at the
// height where the new triangle on pq just meets the angle bound (times 0.95), if that is
// nearer to pq than the circumcentre. It lies between pq's midpoint and the circumcentre,
// inside t's circumcircle, so t is always in the cavity.
void Engine::offcenter(const FaceMesh& fm, int t, double* cc) const {
  int v[3] = {fm.tri().vertex(t, 0), fm.tri().vertex(t, 1), fm.tri().vertex(t, 2)};
  double best = -1;
  const double *P = nullptr, *Q = nullptr;
  for (int i = 0; i < 3; ++i) {
    const double* X = ps_.coords(fm.store_of(v[i]));
    const double* Y = ps_.coords(fm.store_of(v[(i + 1) % 3]));
    const double l = (Y[0] - X[0]) * (Y[0] - X[0]) + (Y[1] - X[1]) * (Y[1] - X[1]);
    if (best < 0 || l < best) {
      best = l;
      P = X;
      Q = Y;
    }
  }
  const double mx = 0.5 * (P[0] + Q[0]), my = 0.5 * (P[1] + Q[1]);
  const double dx = cc[0] - mx, dy = cc[1] - my, dc = std::hypot(dx, dy);
  const double alpha = std::asin(std::min(1.0, 1.0 / (2.0 * opt_.top_radius_edge)));
  const double h = 0.95 * 0.5 * std::sqrt(best) / std::tan(0.5 * alpha);
  if (dc > 0 && h < dc) {
    cc[0] = mx + dx * (h / dc);
    cc[1] = my + dy * (h / dc);
  }
}

// ---------------------------------------------------------------------------------------------
// level 3: rm-tet (Figure 7)

Attempt Engine::rm_tet(const CellJob& job) {
  const Triangulation3D& T = vol_->tri();
  const int32_t t = job.slot;
  if (!T.is_finite(t) || T.generation(t) != job.gen || vol_->label(t) < 0 ||
      (static_cast<size_t>(t) < tet_stuck_.size() && tet_stuck_[static_cast<size_t>(t)] == job.gen + 1)) {
    ++st_.queue_stale;
    return Attempt::Stale;
  }
  auto mark_stuck = [&](int8_t why) {
    if (tet_stuck_.size() <= static_cast<size_t>(t)) {
      tet_stuck_.resize(static_cast<size_t>(T.num_slots()), 0);
      tet_stuck_reason_.resize(static_cast<size_t>(T.num_slots()), 0);
    }
    tet_stuck_[static_cast<size_t>(t)] = job.gen + 1;
    tet_stuck_reason_[static_cast<size_t>(t)] = why;
  };
  double key;
  const int bad = bad_tet(t, &key, true);
  if (bad == 0) {
    ++st_.queue_stale;
    return Attempt::Stale;
  }
  if (bad == 1 && shortest_edge_excused_tet(t)) {
    ++st_.excused_cells;
    if (region_max_size(vol_->label(t)) <= 0) {
      if (tet_excused_.size() <= static_cast<size_t>(t)) tet_excused_.resize(static_cast<size_t>(T.num_slots()), 0);
      tet_excused_[static_cast<size_t>(t)] = job.gen + 1;
    }
    return Attempt::Excused;
  }
  if (over_budget()) return Attempt::Budget;
  double cc[3];
  tet_measure(ps_.coords(T.vertex(t, 0)), ps_.coords(T.vertex(t, 1)), ps_.coords(T.vertex(t, 2)),
              ps_.coords(T.vertex(t, 3)), cc);
  // The circumcentre in doubles; for a sliver whose circumcentre is ill-conditioned (its
  // rounded value outside the circumsphere, so t not in the point's cavity: Misplaced; or on
  // an existing vertex, which a circumcentre inside the open ball of a Delaunay cell cannot
  // be: Duplicate), once more from the exact points (circumcenter_3d_exact). Only if that one
  // fails too, or is beyond doubles, the cell is left for precision.
  bool exact_cc = false;
  auto exact_centre = [&]() {
    exact_cc = true;
    const PointDef P[4] = {ps_.def(T.vertex(t, 0)), ps_.def(T.vertex(t, 1)), ps_.def(T.vertex(t, 2)), ps_.def(T.vertex(t, 3))};
    return circumcenter_3d_exact(P[0], P[1], P[2], P[3], cc) && in_range(cc, 3);
  };
  if (!in_range(cc, 3) && !exact_centre()) {
    mark_stuck(2);
    return Attempt::Unrepresentable;
  }
  int p;
  Added r;
  for (;;) {
    p = ps_.add_volume_point(cc);
    sync_face_store();
    vt_.add(p, VertexRole::Volume, nullptr, 0);
    ++st_.provisional_attempts[3];
    provisional_cell_ = t;
    r = add_point(*vol_, p, Mode::Provisional, t);
    provisional_cell_ = -1;
    if (r != Added::Misplaced && !(r == Added::Duplicate && !exact_cc)) break;
    truncate_store(p);
    ++st_.misplaced_centres;
    if (exact_cc || !exact_centre()) {
      mark_stuck(2);
      return Attempt::Unrepresentable;
    }
  }
  if (r == Added::Inserted) {
    ++steiner_;
    ++st_.vertices[3];
    return Attempt::Inserted;
  }
  if (r == Added::Rejected) {
    ++st_.provisional_rejections[3];
    const int32_t tv[4] = {T.vertex(t, 0), T.vertex(t, 1), T.vertex(t, 2), T.vertex(t, 3)};
    const int queued = queue_rejection(tv, bad == 2 ? 0 : 4);  // size: never excused
    truncate_store(p);
    if (queued < 0) {
      mark_stuck(1);
      ++st_.excused_cells;
      return Attempt::Excused;
    }
    if (queued == 0) {
      mark_stuck(2);
      return Attempt::Unrepresentable;
    }
    // After the lower simplices; the job comes back without its key (work_queue.hpp keeps
    // none at level 3), so into bucket 0: after every worse cell too.
    queue_.push_cell(3, job);
    return Attempt::Deferred;
  }
  truncate_store(p);
  mark_stuck(2);
  return Attempt::Unrepresentable;
}

// ---------------------------------------------------------------------------------------------
// quality

double Engine::region_max_size(int label) const {
  double a = opt_.max_size > 0 ? opt_.max_size : -1;
  if (label > 0) {
    const double r = regions_[static_cast<size_t>(label - 1)].max_size;
    if (r > 0 && (a <= 0 || r < a)) a = r;
  }
  return a;
}

// The bounds are promised on the exact positions. A decision (exact: when a cell is taken off
// the queue to be refined, when the run lists its cells over a bound, and for every cell in the
// final certification rounds, certify_) goes through the predicates: radius_edge_over,
// volume_over, triangle_radius_edge_over, area_over (a certified filter, then the exact stage).
// Without exact, the doubles only screen which cells are queued and in what order: a cell they
// put over a bound or within a relative 2^-20 of one is queued (and decided exactly when it
// comes off the queue); a cell they put clearly within is not, and the certification rounds
// decide it exactly at the end. So no bound is missed, and no cell is refined, because of a
// rounding, while the many cells that refinement creates and destroys again are not each
// decided exactly. Returns 0 within the bounds, 1 over the radius-edge bound, 2 over the size
// bound (a cell over its size bound is refined whatever its shape: an exact decision then
// leaves the radius-edge bound undecided; the screen may return 3, both).
namespace {
constexpr double kScreenLow = 1.0 - 1.0 / (1 << 20);  // the doubles' screen: below this, within

// The exact decisions on a cell's points: on their doubles when all are explicit (most are:
// circumcentres are), on their definitions otherwise (built only then, on the stack).
template <int N>
bool all_explicit(const PointStore& ps, const int32_t* v) {
  for (int i = 0; i < N; ++i)
    if (!ps.is_explicit(v[i])) return false;
  return true;
}

int cell_radius_edge_over(int dim, const PointStore& ps, const int32_t* v, double bound) {
  if (all_explicit<3>(ps, v)) return triangle_radius_edge_over(dim, ps.coords(v[0]), ps.coords(v[1]), ps.coords(v[2]), bound);
  const PointDef P[3] = {ps.def(v[0]), ps.def(v[1]), ps.def(v[2])};
  return triangle_radius_edge_over(dim, P[0], P[1], P[2], bound);
}
int cell_area_over(const PointStore& ps, const int32_t* v, double bound) {
  if (all_explicit<3>(ps, v)) return area_over(ps.coords(v[0]), ps.coords(v[1]), ps.coords(v[2]), bound);
  const PointDef P[3] = {ps.def(v[0]), ps.def(v[1]), ps.def(v[2])};
  return area_over(P[0], P[1], P[2], bound);
}
int cell_radius_edge_over(const PointStore& ps, const int32_t* v, double bound) {
  if (all_explicit<4>(ps, v))
    return radius_edge_over(ps.coords(v[0]), ps.coords(v[1]), ps.coords(v[2]), ps.coords(v[3]), bound);
  const PointDef P[4] = {ps.def(v[0]), ps.def(v[1]), ps.def(v[2]), ps.def(v[3])};
  return radius_edge_over(P[0], P[1], P[2], P[3], bound);
}
int cell_volume_over(const PointStore& ps, const int32_t* v, double bound) {
  if (all_explicit<4>(ps, v)) return volume_over(ps.coords(v[0]), ps.coords(v[1]), ps.coords(v[2]), ps.coords(v[3]), bound);
  const PointDef P[4] = {ps.def(v[0]), ps.def(v[1]), ps.def(v[2]), ps.def(v[3])};
  return volume_over(P[0], P[1], P[2], P[3], bound);
}
}  // namespace

int Engine::bad_triangle(const FaceMesh& fm, int t, double* key, bool exact) const {
  const Triangulation2D& T = fm.tri();
  const int32_t v[3] = {fm.store_of(T.vertex(t, 0)), fm.store_of(T.vertex(t, 1)), fm.store_of(T.vertex(t, 2))};
  const double* A = ps_.coords(v[0]);
  const double* B = ps_.coords(v[1]);
  const double* C = ps_.coords(v[2]);
  exact = exact || certify_;
  const bool quality = dim_ == 2 ? quality_top_ : quality_face_;
  const double maxa = dim_ == 2 ? region_max_size(fm.label(t)) : -1;
  *key = 0;
  int bad = 0;
  if (exact) {
    // Over its size bound, a triangle is refined whatever its shape (and never excused): its
    // radius-edge bound is then not decided (2, not 3).
    if (maxa > 0 && cell_area_over(ps_, v, maxa) > 0) bad |= 2;
    if (bad == 0 && quality && cell_radius_edge_over(dim_, ps_, v, dim_ == 2 ? opt_.top_radius_edge : opt_.face_radius_edge) > 0) bad |= 1;
    if (bad == 0) return 0;
  }
  const CellMeasure m = dim_ == 2 ? triangle_measure_2d(A, B, C) : triangle_measure(A, B, C);
  *key = m.r2;  // (only the queue's order: doubles)
  if (exact) return bad;
  if (quality && !(m.r2 < (dim_ == 2 ? B2_top_ : B2_face_) * kScreenLow)) bad |= 1;
  if (maxa > 0 && !(m.size2 < maxa * maxa * kScreenLow)) bad |= 2;
  return bad;
}

int Engine::bad_tet(int32_t t, double* key, bool exact) const {
  const Triangulation3D& T = vol_->tri();
  const int32_t v[4] = {T.vertex(t, 0), T.vertex(t, 1), T.vertex(t, 2), T.vertex(t, 3)};
  const double* A = ps_.coords(v[0]);
  const double* B = ps_.coords(v[1]);
  const double* C = ps_.coords(v[2]);
  const double* D = ps_.coords(v[3]);
  const double maxv = region_max_size(vol_->label(t));
  exact = exact || certify_;
  *key = 0;
  if (maxv > 0) {
    const double b[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]};
    const double c[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
    const double d[3] = {D[0] - A[0], D[1] - A[1], D[2] - A[2]};
    const double det = b[0] * (c[1] * d[2] - c[2] * d[1]) - b[1] * (c[0] * d[2] - c[2] * d[0]) +
                       b[2] * (c[0] * d[1] - c[1] * d[0]);
    const double ratio2 = det * det / (36.0 * maxv * maxv);
    const bool over = exact ? cell_volume_over(ps_, v, maxv) > 0 : !(ratio2 < kScreenLow);
    if (over) {
      // Too large: the larger first. The key grows with the square of the volume ratio, so
      // the queue's power-of-two buckets are factors of sqrt(2) in volume. Refining the
      // largest tetrahedra first fills the interior before the boundary: fewer circumcentres
      // land near the facets, and fewer facets are split for them (measured on the cube: 13%
      // fewer vertices at max volume 1e-5 than in creation order).
      *key = B2_top_ * std::max(1.0, ratio2);
      return 2;  // (whether it is also skinny does not matter: it is refined anyway)
    }
  }
  if (!quality_top_) return 0;
  if (exact && cell_radius_edge_over(ps_, v, opt_.top_radius_edge) <= 0) return 0;
  const CellMeasure m = tet_measure(A, B, C, D);
  *key = m.r2;  // (only the queue's order: doubles)
  if (exact) return 1;
  return m.r2 < B2_top_ * kScreenLow ? 0 : 1;
}

// The small-angle excuse (features.hpp) of a cell of n vertices: its shortest edge, found by
// exact comparisons (longer_than), joins two features meeting at a small angle; on a tie, any
// one of the shortest edges does.
bool Engine::shortest_edge_excused(const int32_t* v, int n) const {
  if (!feat_.any_small()) return false;
  {
    // Most cells have one edge clearly the shortest: the filter on the stored filter
    // coordinates says which, without the exact length comparisons below.
    FilterCoords fc[4];
    for (int i = 0; i < n; ++i) ps_.filter_coords(v[i], &fc[i]);
    const int k = shortest_edge_filtered(dim_, fc, n);
    for (int i = 0, c = 0; k >= 0 && i < n; ++i)
      for (int j = i + 1; j < n; ++j, ++c)
        if (c == k) return feat_.excused_edge(vt_, v[i], v[j]);
  }
  PointDef P[4];
  for (int i = 0; i < n; ++i) P[i] = ps_.def(v[i]);
  int best[6][2];
  int nbest = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const int c = nbest == 0 ? -1 : longer_than(dim_, P[i], P[j], 1.0, P[best[0][0]], P[best[0][1]], 1.0);
      if (c > 0) continue;
      if (c < 0) nbest = 0;
      best[nbest][0] = i;
      best[nbest][1] = j;
      ++nbest;
    }
  for (int k = 0; k < nbest; ++k)
    if (feat_.excused_edge(vt_, v[best[k][0]], v[best[k][1]])) return true;
  return false;
}

bool Engine::shortest_edge_excused_tri(const FaceMesh& fm, int t) const {
  const int32_t v[3] = {fm.store_of(fm.tri().vertex(t, 0)), fm.store_of(fm.tri().vertex(t, 1)),
                        fm.store_of(fm.tri().vertex(t, 2))};
  return shortest_edge_excused(v, 3);
}

bool Engine::shortest_edge_excused_tet(int32_t t) const {
  const Triangulation3D& T = vol_->tri();
  const int32_t v[4] = {T.vertex(t, 0), T.vertex(t, 1), T.vertex(t, 2), T.vertex(t, 3)};
  return shortest_edge_excused(v, 4);
}

void Engine::push_triangle(int face, int t) {
  double key;
  if (bad_triangle(*faces_[static_cast<size_t>(face)], t, &key, false) != 0) push_triangle_job(face, t, key);
}

void Engine::push_triangle_job(int face, int t, double key) {
  const FaceMesh& fm = *faces_[static_cast<size_t>(face)];
  CellJob j;
  j.key = key;
  j.mesh = face;
  j.slot = t;
  j.gen = fm.tri().generation(t);
  queue_.push_cell(2, j);
}

// push_tet for every tetrahedron of the domain, in slot order: decided in chunks of slots on
// one or two threads (bad_tet reads only), then the bad ones queued in order.
void Engine::push_domain_tets() {
  const Triangulation3D& T = vol_->tri();
  const size_t slots = static_cast<size_t>(T.num_slots());
  constexpr size_t kChunk = 2048;
  const size_t chunks = (slots + kChunk - 1) / kChunk;
  struct Bad {
    int32_t t;
    double key;
    uint64_t where;
  };
  std::vector<std::vector<Bad>> bad(chunks);
  set_where_grid();  // (then tet_where only reads)
  both(chunks, [&](size_t c, int) {
    for (size_t i = c * kChunk; i < std::min(slots, (c + 1) * kChunk); ++i) {
      const int32_t t = static_cast<int32_t>(i);
      double key;
      if (T.is_finite(t) && vol_->label(t) >= 0 && bad_tet(t, &key, false) != 0) bad[c].push_back({t, key, tet_where(t)});
    }
  });
  for (const auto& list : bad)
    for (const Bad& b : list) push_tet_job(b.t, b.key, b.where);
}

void Engine::push_tet(int32_t t) {
  double key;
  if (bad_tet(t, &key, false) != 0) push_tet_job(t, key);
}

void Engine::push_tet_job(int32_t t, double key) {
  set_where_grid();
  push_tet_job(t, key, tet_where(t));
}

void Engine::push_tet_job(int32_t t, double key, uint64_t where) {
  CellJob j;
  j.key = key;
  j.mesh = 0;
  j.slot = t;
  j.gen = vol_->tri().generation(t);
  j.where = where;
  queue_.push_cell(3, j);
}

// The Morton (Z-order) index of tetrahedron t's centroid on a 2^21 grid over the input's
// bounding box: the order of jobs inside a level-3 bucket (work_queue.hpp). An ordering
// heuristic only (no geometric decision is taken from it). Hilbert indices cost 24.6 M
// instructions on the cube at max volume 1e-4 (a tenth of the run) and sped the refinement up
// no more (at 1e-6: 0.75x against Morton's 0.76x).
uint64_t Engine::tet_where(int32_t t) const {
  const Triangulation3D& T = vol_->tri();
  uint32_t q[3];
  for (int k = 0; k < 3; ++k) {
    double c = 0;
    for (int i = 0; i < 4; ++i) c += ps_.coords(T.vertex(t, i))[k];
    const double x = (0.25 * c - where_lo_[k]) * where_scale_;
    q[k] = x >= 0 ? (x < 0x1p21 ? static_cast<uint32_t>(x) : (1u << 21) - 1) : 0;  // NaN: 0
  }
  return morton_index3(q);
}

void Engine::set_where_grid() {
  if (!(where_scale_ >= 0)) {
    double hi[3];
    for (int k = 0; k < 3; ++k) where_lo_[k] = hi[k] = nin_ > 0 ? ps_.coords(0)[k] : 0.0;
    for (int v = 1; v < nin_; ++v)
      for (int k = 0; k < 3; ++k) {
        where_lo_[k] = std::min(where_lo_[k], ps_.coords(v)[k]);
        hi[k] = std::max(hi[k], ps_.coords(v)[k]);
      }
    const double extent = std::max({hi[0] - where_lo_[0], hi[1] - where_lo_[1], hi[2] - where_lo_[2]});
    where_scale_ = extent > 0 && std::isfinite(extent) ? 0x1p21 / extent : 0.0;
  }
}

int Engine::unrefined_reason_top(int t) const {
  double key;
  int bad;
  const std::vector<uint32_t>* stuck;
  const std::vector<int8_t>* why;
  uint32_t gen;
  if (left_complete_ && !std::binary_search(left_top_.begin(), left_top_.end(), static_cast<int32_t>(t))) return 0;
  if (dim_ == 2) {
    bad = bad_triangle(*top_face_, t, &key, true);
    if (bad == 1 && shortest_edge_excused_tri(*top_face_, t)) return 1;
    stuck = &face_stuck_[0];
    why = &face_stuck_reason_[0];
    gen = top_face_->tri().generation(t);
  } else {
    // Excused by rm_tet in this generation, and no size bound on its region then or now:
    // bad_tet and shortest_edge_excused_tet would say the same again (see tet_excused_).
    if (static_cast<size_t>(t) < tet_excused_.size() && tet_excused_[static_cast<size_t>(t)] == vol_->tri().generation(t) + 1 &&
        region_max_size(vol_->label(t)) <= 0)
      return 1;
    bad = bad_tet(t, &key, true);
    // A stopped run lists a cell over a bound that was not tried as left by the budget (3,
    // below) without first asking whether a small angle would excuse it: the excuse's search
    // costs more than the cell's bound, and the run is incomplete either way.
    if (bad == 1 && !stopped_ && shortest_edge_excused_tet(t)) return 1;
    stuck = &tet_stuck_;
    why = &tet_stuck_reason_;
    gen = vol_->tri().generation(t);
  }
  if (bad == 0) return 0;
  if (static_cast<size_t>(t) < stuck->size() && (*stuck)[static_cast<size_t>(t)] == gen + 1) return (*why)[static_cast<size_t>(t)];
  return stopped_ ? 3 : 2;
}

// ---------------------------------------------------------------------------------------------
// 2D, Triangle's -c: every convex hull edge that is not yet a segment becomes an input edge
// (such edges join input vertices: a segment vertex on the hull lies on a hull segment).

void Engine::add_hull_segments() {
  const Triangulation2D& T = top_face_->tri();
  if (!top_face_->initialized()) return;
  std::vector<std::pair<int, int>> hull;
  for (int g = 0; g < T.num_slots(); ++g) {
    if (!T.is_alive(g) || !T.is_ghost(g)) continue;
    int e = 0;
    while (T.vertex(g, e) != Triangulation2D::INFINITE_VERTEX) ++e;
    const int a = T.vertex(g, (e + 1) % 3), b = T.vertex(g, (e + 2) % 3);
    if (em_.find(a, b) < 0) hull.emplace_back(b, a);  // counterclockwise along the hull
  }
  for (const auto& [a, b] : hull) {
    const int e = feat_.add_edge(a, b);
    em_.add_input_edge(e);
    const int id = em_.find(a, b);
    const int slot = top_face_->tri().find_edge(a, b);
    if (slot < 0 || id < 0) continue;
    top_face_->tri().set_constraint_slot(slot, true);
    const int o = top_face_->tri().vertex(slot / 3, slot % 3);  // the apex opposite the hull edge
    if (o >= 0 && top_face_->tri().geometry().in_diametral(a, b, o) > 0) queue_.push_subsegment(id);
  }
}

// ---------------------------------------------------------------------------------------------
// budgets, progress, self-check

bool Engine::over_budget() {
  if (stopped_) return true;
  if (input_refused_ && input_refused_->load(std::memory_order_relaxed)) {
    stopped_ = true;
    stop_reason_ = "input refused";
  } else if (opt_.max_steiner >= 0 && steiner_ >= opt_.max_steiner) {
    stopped_ = true;
    stop_reason_ = "max_steiner";
  } else if ((opt_.time_limit > 0 || opt_.verbose > 0) && (ops_ & 255) == 0) {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - t0_).count();
    if (opt_.time_limit > 0 && s > opt_.time_limit) {
      stopped_ = true;
      stop_reason_ = "time_limit";
    }
    if (opt_.verbose > 0 && std::chrono::duration<double>(now - last_progress_).count() > 2.0) {
      last_progress_ = now;
      progress();
    }
  }
  return stopped_;
}

void Engine::progress() {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  std::fprintf(stderr,
               "incremesh: %.1f s, %lld vertices (%lld segment, %lld facet, %lld volume), queue %zu / %zu / %zu\n", s,
               static_cast<long long>(st_.vertices[0] + st_.vertices[1] + st_.vertices[2] + st_.vertices[3]),
               static_cast<long long>(st_.vertices[1]), static_cast<long long>(st_.vertices[2]),
               static_cast<long long>(st_.vertices[3]), queue_.size(1), queue_.size(2), queue_.size(3));
}

// Subsegments that are not edges of the top mesh, and (3D) "in" facets that are not faces of
// the 3D mesh.
int64_t Engine::count_missing() const {
  int64_t n = 0;
  const VolumeMesh::PieceIndex& ix = dim_ == 3 ? piece_index() : piece_index_;
  for (int id = 0; id < em_.size(); ++id) {
    if (!em_.alive(id)) continue;
    const SubSeg& s = em_.sub(id);
    if (!vt_.in_top(s.a) || !vt_.in_top(s.b)) {
      ++n;
      continue;
    }
    if (dim_ == 2) n += top_face_->tri().find_edge(s.a, s.b) < 0 && top_face_->tri().find_edge(s.b, s.a) < 0;
    else n += vol_->piece_edge(ix, id) == Triangulation3D::NO_TET;
  }
  if (dim_ == 2) return n;
  for (size_t f = 0; f < faces_.size(); ++f) {
    const FaceMesh& fm = *faces_[f];
    const Triangulation2D& T = fm.tri();
    for (int t = 0; t < T.num_slots(); ++t) {
      if (!T.is_alive(t) || T.is_ghost(t) || fm.label(t) < 0) continue;
      n += vol_->piece_face(ix, static_cast<int>(f), t) < 0;
    }
  }
  return n;
}

void Engine::run_self_check() {
  std::string why;
  for (const auto& fm : faces_) {
    if (!fm->initialized()) continue;
    if (!fm->tri().is_valid(1, &why)) {
      self_check_ = "face mesh " + std::to_string(fm->index()) + ": " + why;
      return;
    }
  }
  if (dim_ == 2) {
    self_check_ = "ok";
    return;
  }
  if (!vol_->tri().is_valid(1, &why)) {
    self_check_ = "3D mesh: " + why;
    return;
  }
  for (int id = 0; id < em_.size(); ++id) {
    if (!em_.alive(id)) continue;
    const SubSeg& s = em_.sub(id);
    if (vol_->tri().find_edge(s.a, s.b) == Triangulation3D::NO_TET) {
      self_check_ = "subsegment " + std::to_string(s.a) + "-" + std::to_string(s.b) + " of input edge " +
                    std::to_string(s.edge) + " is not an edge of the 3D mesh";
      return;
    }
  }
  for (const auto& fm : faces_) {
    const Triangulation2D& T = fm->tri();
    for (int t = 0; t < T.num_slots(); ++t) {
      if (!T.is_alive(t) || T.is_ghost(t) || fm->label(t) < 0) continue;
      const int a = fm->store_of(T.vertex(t, 0)), b = fm->store_of(T.vertex(t, 1)), c = fm->store_of(T.vertex(t, 2));
      if (vol_->tri().find_face(a, b, c) < 0) {
        self_check_ = "facet (" + std::to_string(a) + ", " + std::to_string(b) + ", " + std::to_string(c) +
                      ") of input facet " + std::to_string(fm->index()) +
                      "'s 2D mesh is not a face of the 3D mesh (2D/3D disagreement)";
        return;
      }
    }
  }
  self_check_ = "ok";
}

// ---------------------------------------------------------------------------------------------
// output

void Engine::index_pieces(VolumeMesh::PieceIndex* ix, bool always) const {
  // (its scan in halves with a second thread)
  const VolumeMesh::InParallel par = [this](const std::function<void()>& a, const std::function<void()>& b) {
    in_parallel(a, b);
  };
  vol_->index_pieces(ix, always, beside_ ? &par : nullptr);
}

const VolumeMesh::PieceIndex& Engine::piece_index() const {
  if (piece_index_at_ != steiner_) {
    index_pieces(&piece_index_, false);
    piece_index_at_ = steiner_;
  }
  return piece_index_;
}

void Engine::release_for_output() {
  queue_.release();
  piece_index_ = VolumeMesh::PieceIndex();
  piece_index_at_ = -1;
  std::vector<uint32_t>().swap(tet_stuck_);
  std::vector<int8_t>().swap(tet_stuck_reason_);
  std::vector<uint32_t>().swap(tet_excused_);
  std::vector<std::vector<uint32_t>>().swap(face_stuck_);
  std::vector<std::vector<int8_t>>().swap(face_stuck_reason_);
  std::vector<std::unique_ptr<FaceMesh>>().swap(faces_);  // they refer to ps_, vt_, em_: first
  facet_tris_ = FacetTriangles();
  top_face_ = nullptr;
  face_ps_.reset();
  if (vol_) vol_->tri().release_topology();
  em_ = EdgeMeshes();
}

void Engine::release_vertices() {
  ps_ = PointStore(dim_);
  face_ps_.reset();
  vt_ = VertexTable();
}

}  // namespace incremesh
