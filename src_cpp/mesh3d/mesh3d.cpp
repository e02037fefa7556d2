// mesh3d.cpp: the 3D mesher's front door (mesh3d.hpp): the PLC is checked exactly
// (plc/plc.hpp), handed to the refinement engine as a dimension-3 input (src_cpp/refine/), and
// the engine's meshes are read back into Mesh3DOutput.
#include "mesh3d/mesh3d.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "plc/angles.hpp"
#include "plc/facet_region.hpp"
#include "plc/intersections.hpp"
#include "refine/engine.hpp"

namespace incremesh {

namespace {

uint64_t predicate_total(bool exact) {
  uint64_t n = 0;
  for (int k = 0; k < static_cast<int>(Pred::Count); ++k) n += exact ? g_pred_stats[k].exact : g_pred_stats[k].calls;
  return n;
}

// Gives the heap's free pages back to the system. glibc keeps the pages of freed blocks in its
// heap, in pieces too small for the output's next large arrays, which would then come on top.
void return_free_pages() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

// Writes the results in the order that needs the least memory at its peak: the boundary and the
// list of cells over a bound first (they read the whole engine), then the vertices with the
// engine down to its points, tetrahedra and labels (Engine::release_for_output), then the
// tetrahedra alone (Engine::release_vertices), written over the 3D kernel's slot array
// (write_rows_in_place).
void write_output(Engine& eng, const Mesh3DInput& in, const PlcRelations& rel, Mesh3DOutput* out) {
  const PointStore& ps = eng.store();
  const VertexTable& vt = eng.vertices();
  VolumeMesh& vm = eng.volume();
  Triangulation3D& T = vm.tri();
  const int nv = ps.size();
  std::vector<int32_t> newid(static_cast<size_t>(nv), -1);
  int64_t ntets = 0;
  {
    std::vector<uint8_t> used(static_cast<size_t>(nv), 0);
    for (int32_t t = 0; t < T.num_slots(); ++t)
      if (T.is_finite(t) && vm.label(t) >= 0) {
        ++ntets;
        for (int i = 0; i < 4; ++i) used[static_cast<size_t>(T.vertex(t, i))] = 1;
      }
    int32_t k = 0;
    for (int v = 0; v < nv; ++v) {
      const VertexRole r = vt.role(v);
      const bool keep = r == VertexRole::Input ||
                        ((r == VertexRole::Segment || r == VertexRole::Face) && vt.in_top(v)) ||
                        (r == VertexRole::Volume && vt.in_top(v) && used[static_cast<size_t>(v)]);
      if (keep) newid[static_cast<size_t>(v)] = k++;
    }
    const size_t n = static_cast<size_t>(k);
    out->xyz.reserve(3 * n);
    out->vkind.reserve(n);
    out->vedge.reserve(n);
    out->vedge_ab.reserve(2 * n);
    out->vedge_s.reserve(n);
    out->vface.reserve(n);
    out->vface_frame.reserve(3 * n);
    out->vface_uv.reserve(2 * n);
  }
  // The boundary here and, beside it (on the second thread, if any: Engine::in_parallel), the
  // list of cells over a bound; neither writes what the other reads.
  eng.in_parallel(
      [&] {
        const auto& edges = eng.features().edges();
        // Facets: each face mesh's "in" triangles, and those of them that are faces of the 3D mesh
        // next to the domain (every one of them, when the run completed). A facet none of whose
        // triangles is next to the domain lies outside it, with the exterior (or a volume hole) on
        // both sides: a dangling facet that the carving (Section 6) removed with the cells around
        // it. Its own mesh is not part of the result; the facet is listed in exterior_facets. (Only
        // once the volume is marked: a run stopped before that has no domain cells at all.)
        const auto next_to_domain = [&](int32_t t3, int32_t n3) {
          return (T.is_finite(t3) && vm.label(t3) >= 0) || (T.is_finite(n3) && vm.label(n3) >= 0);
        };
        std::vector<int32_t> tris;
        std::vector<uint8_t> kept;
        const VolumeMesh::PieceIndex& ix = eng.piece_index();  // the facets' triangles and subsegments
        for (int f = 0; f < eng.num_faces(); ++f) {
          const FaceMesh& fm = eng.face(f);
          const Triangulation2D& F = fm.tri();
          if (!fm.initialized()) continue;
          tris.clear();
          kept.clear();
          bool any_inside = false, any_outside = false;
          for (int t = 0; t < F.num_slots(); ++t) {
            if (!F.is_alive(t) || F.is_ghost(t) || fm.label(t) < 0) continue;
            const int a = fm.store_of(F.vertex(t, 0)), b = fm.store_of(F.vertex(t, 1)), c = fm.store_of(F.vertex(t, 2));
            const int32_t tri[3] = {newid[static_cast<size_t>(a)], newid[static_cast<size_t>(b)], newid[static_cast<size_t>(c)]};
            tris.insert(tris.end(), tri, tri + 3);
            const int32_t packed = vm.piece_face(ix, f, t);
            const bool inside = packed >= 0 && next_to_domain(packed >> 2, T.neighbor(packed >> 2, packed & 3));
            kept.push_back(inside ? 1 : 0);
            any_inside |= inside;
            any_outside |= packed >= 0 && !inside;
          }
          if (vm.marked() && !any_inside && any_outside) {
            out->exterior_facets.push_back(f);
            continue;
          }
          for (size_t i = 0; i < kept.size(); ++i) {
            out->facet_triangles.insert(out->facet_triangles.end(), &tris[3 * i], &tris[3 * i] + 3);
            out->facet_triangle_facet.push_back(f);
            if (!kept[i]) continue;
            out->triangles.insert(out->triangles.end(), &tris[3 * i], &tris[3 * i] + 3);
            out->triangle_facet.push_back(f);
            out->triangle_marker.push_back(eng.features().facets()[static_cast<size_t>(f)].marker);
          }
        }
        for (size_t e = 0; e < edges.size(); ++e) {
          out->edges.push_back(edges[e].v0);
          out->edges.push_back(edges[e].v1);
          out->edge_segment.push_back(rel.edges[e].segment);
        }
        // The pieces of the input edges, except those that are edges of the 3D mesh with no cell of
        // the domain around them (the pieces of an input edge outside the domain: of an exterior
        // facet, or a free segment outside the volume). A piece that is not an edge of the 3D mesh
        // (an incomplete run's encroached subsegment) is reported as it is. Only the edges that can
        // be outside are looked at: free segments, and edges all of whose facets are exterior (an
        // edge on a facet next to the domain is in its closure); none before the volume is marked.
        std::vector<uint8_t> may_be_outside(edges.size(), 0);
        for (size_t e = 0; e < edges.size() && vm.marked(); ++e) {
          bool all_out = true;
          for (const int32_t f : edges[e].facets)
            all_out = all_out && std::binary_search(out->exterior_facets.begin(), out->exterior_facets.end(), f);
          may_be_outside[e] = all_out ? 1 : 0;
        }
        const EdgeMeshes& em = eng.edge_meshes();
        for (int id = 0; id < em.size(); ++id) {
          if (!em.alive(id)) continue;
          const int sa = em.sub(id).a, sb = em.sub(id).b;
          const int a = newid[static_cast<size_t>(sa)], b = newid[static_cast<size_t>(sb)];
          if (a < 0 || b < 0) continue;
          const int32_t t0 = may_be_outside[static_cast<size_t>(em.sub(id).edge)] ? vm.piece_edge(ix, id) : Triangulation3D::NO_TET;
          if (t0 != Triangulation3D::NO_TET) {
            bool inside = false;
            T.around_edge(t0, sa, sb, [&](int32_t t) {
              inside = T.is_finite(t) && vm.label(t) >= 0;
              return !inside;
            });
            if (!inside) continue;
          }
          out->subsegments.push_back(a);
          out->subsegments.push_back(b);
          out->subsegment_edge.push_back(em.sub(id).edge);
        }
      },
      [&] {
        // The cells over a bound (row numbers: the tetrahedra's order below).
        int64_t row = 0;
        for (int32_t t = 0; t < T.num_slots(); ++t) {
          if (!T.is_finite(t) || vm.label(t) < 0) continue;
          const int why = eng.unrefined_reason_top(t);
          if (why != 0) {
            out->unrefined.push_back(row);
            out->unrefined_reason.push_back(static_cast<int8_t>(why));
          }
          ++row;
        }
      });
  // The vertices, with the engine down to its store, vertex table, tetrahedra and labels ...
  eng.release_for_output();
  return_free_pages();
  for (int v = 0; v < nv; ++v) {
    if (newid[static_cast<size_t>(v)] < 0) continue;
    const VertexRole r = vt.role(v);
    const double* X = ps.coords(v);
    out->xyz.insert(out->xyz.end(), X, X + 3);
    out->vkind.push_back(static_cast<int8_t>(r));
    int64_t ab[2] = {-1, -1}, frame[3] = {-1, -1, -1};
    double s = 0, uv[2] = {0, 0};
    int64_t edge = -1, face = -1;
    if (r == VertexRole::Segment) {
      int32_t a, b;
      double t;
      ps.segment_def(v, &a, &b, &t);
      edge = vt.edge(v);
      ab[0] = a;
      ab[1] = b;
      s = t;
    } else if (r == VertexRole::Face) {
      int32_t o, p, q;
      ps.face_def(v, &o, &p, &q, &uv[0], &uv[1]);
      face = vt.face(v);
      frame[0] = o;
      frame[1] = p;
      frame[2] = q;
    }
    out->vedge.push_back(edge);
    out->vedge_ab.insert(out->vedge_ab.end(), ab, ab + 2);
    out->vedge_s.push_back(s);
    out->vface.push_back(face);
    out->vface_frame.insert(out->vface_frame.end(), frame, frame + 3);
    out->vface_uv.insert(out->vface_uv.end(), uv, uv + 2);
  }
  // ... and the tetrahedra, with nothing else of the engine left.
  eng.release_vertices();
  return_free_pages();
  out->tet_region.resize(static_cast<size_t>(ntets));
  out->tet_attribute.resize(static_cast<size_t>(ntets));
  size_t r = 0;
  const int64_t rows = T.write_rows_in_place([&](int32_t t, const int32_t* v, int64_t* dst) {
    const int label = vm.label(t);
    if (label < 0) return false;
    for (int i = 0; i < 4; ++i) dst[i] = newid[static_cast<size_t>(v[i])];
    out->tet_region[r] = label;
    out->tet_attribute[r] = label > 0 ? in.regions[static_cast<size_t>(label - 1)].attribute : 0.0;
    ++r;
    return true;
  });
  int64_t* data = nullptr;
  std::shared_ptr<void> owner = T.take_rows(rows, &data);
  out->tets = SharedArray<int64_t>(std::move(owner), data, static_cast<size_t>(4 * rows));
}

// The sides of each edge its facets' regions lie on (InputEdge::sides: dihedral angles,
// refine/features.hpp), decided from the facets' regions.
std::vector<std::vector<uint8_t>> edge_sides(const PlcRelations& rel, FacetRegions& regions) {
  std::vector<std::vector<uint8_t>> sides(rel.edges.size());
  for (size_t e = 0; e < rel.edges.size(); ++e) {
    const PlcEdge& E = rel.edges[e];
    if (E.facets.size() < 2) continue;
    sides[e].reserve(E.facets.size());
    for (const int32_t f : E.facets) {
      bool left = false, right = false;
      regions.edge_sides(f, E.a, E.b, &left, &right);
      sides[e].push_back(static_cast<uint8_t>((left ? 1 : 0) | (right ? 2 : 0)));
    }
  }
  return sides;
}

// The shares of the engine's work handed to the second thread (Engine::set_beside), run there
// in the order given: while it waits for them (serve) and between the steps of its
// intersection check (run_pending). Once closed, push() refuses (the caller runs the job).
class Jobs {
 public:
  // Queues f, or returns false (the caller then runs it): closed, or called from the serving
  // thread itself (a share asking for a share).
  bool push(std::function<void()> f) {
    if (std::this_thread::get_id() == server_.load()) return false;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (closed_) return false;
      queue_.push_back(std::move(f));
    }
    cv_.notify_one();
    return true;
  }
  // Runs jobs as they come until released (or closed).
  void serve_until_released() { serve([this] { return released_ || closed_; }); }
  // Runs jobs as they come until closed (the jobs queued before close() included).
  void serve_until_closed() { serve([this] { return closed_; }); }
  // Runs the jobs queued now.
  void run_pending() {
    server_.store(std::this_thread::get_id());
    for (std::function<void()> f; take(&f);) f();
  }
  void release() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      released_ = true;
    }
    cv_.notify_all();
  }
  void close() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      closed_ = true;
    }
    cv_.notify_all();
  }

 private:
  bool take(std::function<void()>* f) {
    std::lock_guard<std::mutex> lock(mu_);
    if (queue_.empty()) return false;
    *f = std::move(queue_.front());
    queue_.pop_front();
    return true;
  }
  template <class Done>
  void serve(const Done& done) {
    server_.store(std::this_thread::get_id());
    for (;;) {
      std::function<void()> f;
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [&] { return done() || !queue_.empty(); });
        if (queue_.empty()) return;
        f = std::move(queue_.front());
        queue_.pop_front();
      }
      f();
    }
  }
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> queue_;
  bool released_ = false, closed_ = false;
  std::atomic<std::thread::id> server_{};
};

// What the second thread does (mesh3d below): the facet regions of stage 4 and, if
// `with_sides`, the edges' sides from them; once the engine's features have their structure
// (`ready`), the engine's small-angle classification with those sides (`classified`); then the
// engine's shares of work before its input gate (`jobs`: the input points into the face
// meshes, a share of their checks); then, released by the gate, the input's stage 4 (the
// intersections) on those regions, running the engine's later shares between its steps, and
// `refused` if it fails; then more shares until closed. The classification and stage 4 count no
// predicate calls (the shares count theirs aside: Engine::in_parallel).
struct InputCheck {
  PlcResult result;
  std::exception_ptr classify_error;  // of the regions, sides or classification (memory)
  std::exception_ptr error;           // of stage 4 (memory); both rethrown by the caller
  std::promise<void> classified;
  std::promise<void> checked;  // stage 4 done (or left out): result, error and refused are set
  std::atomic<bool> refused{false};
  bool with_sides = false;
  std::vector<std::vector<uint8_t>> sides;
  // Stage 4 (and the sides) on the calling thread: no second thread to be had.
  void stage4(const Plc& plc, const PlcRelations& rel) {
    FacetRegions regions(plc);
    result = check_intersections(plc, rel, PlcCheckOptions().time_limit, &regions);
    if (with_sides && result.status == PlcStatus::Ok) sides = edge_sides(rel, regions);
  }
  void operator()(const Plc& plc, const PlcRelations& rel, std::future<Engine*> ready, Jobs& jobs) {
    std::unique_ptr<FacetRegions> regions;
    pause_pred_stats(true);
    try {
      regions = std::make_unique<FacetRegions>(plc);
      if (with_sides) sides = edge_sides(rel, *regions);
      ready.get()->classify_features(plc.xyz.data(), with_sides ? &sides : nullptr);
    } catch (...) {  // (a broken promise: the caller is leaving)
      classify_error = std::current_exception();
    }
    classified.set_value();
    jobs.serve_until_released();
    if (!classify_error) {
      try {
        const std::function<void()> pause = [&jobs] { jobs.run_pending(); };
        result = check_intersections(plc, rel, PlcCheckOptions().time_limit, regions.get(), &pause);
      } catch (...) {
        error = std::current_exception();
      }
      if (error || result.status != PlcStatus::Ok) refused.store(true);
    }
    regions.reset();
    pause_pred_stats(false);
    checked.set_value();
    jobs.serve_until_closed();
  }
  bool passed() const { return !classify_error && !error && result.status == PlcStatus::Ok; }
};

// The second thread, joined however the scope is left.
struct Second {
  std::thread t;
  void join() {
    if (t.joinable()) t.join();
  }
  ~Second() { join(); }
};

}  // namespace

PlcStatus mesh3d(const Mesh3DInput& in, const Mesh3DOptions& opt, Mesh3DOutput* out) {
  Mesh3DInput copy = in;
  return mesh3d(std::move(copy), opt, out);
}

PlcStatus mesh3d(Mesh3DInput&& in, const Mesh3DOptions& opt, Mesh3DOutput* out) {
  *out = Mesh3DOutput();
  const auto t0 = std::chrono::steady_clock::now();
  Plc plc = std::move(in.plc);
  plc.dim = 3;
  PlcRelations rel;
  // With two threads, stage 4 of the checks (the improper intersections, by far the costliest)
  // runs on the second thread beside the refinement. First that thread builds the facet regions
  // and decides the edges' sides, and classifies the features' small angles once the engine has
  // built their structure (Engine::prepare(false)), while this one classifies the angles (if
  // classify_angles) and builds the engine; then it inserts the input points into the facets'
  // 2D meshes while this one inserts them into the volume mesh (Engine::insert_inputs_beside),
  // and it takes a share of their checks (these shares, and every later one, through
  // Engine::set_beside and Jobs). The set-up, the classification and the insertion of the input
  // points are pure functions of the input checked by stages 1-3 (plc/facet_region.hpp;
  // Delaunay insertion and the facets' 2D meshes need no more), and nothing reads the
  // classification before Engine::run's input gate, where this thread waits for it. Then the
  // second thread runs stage 4 while this one refines; a failing stage 4 stops the refinement
  // (Engine::set_input_check), and after run() this thread waits for stage 4: the input is
  // refused with the error one thread returns, or the mesh is written. The second thread reads
  // `plc` and `rel`, so the engine gets copies of what it would take over.
  const bool two = opt.threads >= 2;
  PlcCheckOptions checks;
  checks.intersections = !two;
  // The facet regions of this thread, built once for the intersection check, the angles and
  // the edges' sides below (then freed); with two threads and no angle classification the
  // second thread decides the sides on its own regions (InputCheck) and this one builds none.
  std::unique_ptr<FacetRegions> regions;
  if (!two || opt.classify_angles) regions = std::make_unique<FacetRegions>(plc);
  out->error = analyze_plc(plc, &rel, checks, regions.get());
  if (out->error.status != PlcStatus::Ok) return out->error.status;
  // (declared in this order so that, however the scope is left, the promise is broken before
  // the second thread is joined, and the engine outlives the thread)
  std::unique_ptr<Engine> eng;
  bool beside_thread = false;  // the second thread started (InputCheck)
  InputCheck check;
  Jobs jobs;
  Second second;
  std::promise<Engine*> ready;
  struct Closer {  // (closes the second thread's jobs before it is joined)
    Jobs& jobs;
    ~Closer() { jobs.close(); }
  } closer{jobs};
  check.with_sides = !regions;
  if (two) {
    try {
      second.t = std::thread([&, f = ready.get_future()]() mutable { check(plc, rel, std::move(f), jobs); });
    } catch (const std::system_error&) {
      // no thread to be had: on this one (and the classification is the engine's, with the
      // sides the check decided)
      check.stage4(plc, rel);
    }
  }
  const PlcAngles angles = opt.classify_angles ? classify_angles(plc, rel, regions.get()) : PlcAngles();
  // The edges' sides, decided before the coordinates move to the engine (or on the second
  // thread, which hands them to the classification: check.with_sides).
  std::vector<std::vector<uint8_t>> sides;
  if (regions) sides = edge_sides(rel, *regions);
  else if (!second.t.joinable()) sides = std::move(check.sides);
  sides.resize(rel.edges.size());
  regions.reset();
  // The engine takes the checked input over: the coordinates, polygons, holes and edge-facet
  // lists move (write_output() reads only rel.edges[e].segment from here on); with a second
  // thread still reading them, they are copied.
  EngineInput ein;
  ein.dim = 3;
  ein.xyz = two ? plc.xyz : std::move(plc.xyz);
  ein.edges.reserve(rel.edges.size());
  for (size_t e = 0; e < rel.edges.size(); ++e) {
    PlcEdge& E = rel.edges[e];
    ein.edges.push_back({E.a, E.b, two ? E.facets : std::move(E.facets), std::move(sides[e])});
  }
  ein.facets.reserve(plc.facets.size());
  for (PlcFacet& F : plc.facets) {
    InputFacet f;
    f.polygons = two ? F.polygons : std::move(F.polygons);
    f.holes = two ? F.holes : std::move(F.holes);
    for (int i = 0; i < 3; ++i) f.frame[i] = F.frame[i];
    f.region_axis = F.axis;
    f.marker = F.marker;
    ein.facets.push_back(std::move(f));
  }
  ein.holes = in.holes;
  for (const Region3D& r : in.regions) {
    EngineRegion er;
    er.x[0] = r.x;
    er.x[1] = r.y;
    er.x[2] = r.z;
    er.attribute = r.attribute;
    er.max_size = r.max_volume;
    ein.regions.push_back(er);
  }
  EngineOptions eo;
  eo.dim = 3;
  eo.top_radius_edge = opt.max_radius_edge;
  eo.face_radius_edge = opt.max_facet_radius_edge;
  eo.max_size = opt.max_volume;
  eo.max_steiner = opt.max_steiner;
  eo.time_limit = opt.time_limit;
  eo.small_angle_deg = opt.small_angle_deg;
  eo.self_check = opt.self_check;
  eo.verbose = opt.verbose;
  eo.rounded_points = opt.rounded_points;
  eng = std::make_unique<Engine>(std::move(ein), eo);
  const bool beside = second.t.joinable();  // the classification on the second thread
  beside_thread = beside;
  eng->prepare(!beside);
  if (two) {
    ready.set_value(eng.get());
    if (beside) {
      // Every share of the engine's work goes to the second thread (Jobs); once it is closed,
      // to this one.
      eng->set_beside([&jobs](std::function<void()> task) {
        auto done = std::make_shared<std::promise<void>>();
        std::shared_future<void> finished = done->get_future().share();
        if (!jobs.push([task, done] {
              task();
              done->set_value();
            })) {
          task();
          return std::function<void()>();
        }
        return std::function<void()>([finished] { finished.wait(); });
      });
      // The gate waits for the classification only; stage 4 goes on beside the refinement, which
      // stops if it fails (Engine::set_input_check), and this thread waits for it after run().
      std::future<void> classified = check.classified.get_future();
      eng->set_input_gate([&jobs, &check, classified = classified.share()] {
        jobs.release();
        classified.wait();
        return !check.classify_error;
      });
      eng->set_input_check(&check.refused);
    } else {
      eng->set_input_gate([&check] { return check.passed(); });
    }
  }
  out->angles = angles;
  // The predicate calls of the meshing proper (the input checks and the features' set-up not
  // counted: with two threads they overlap).
  const uint64_t calls0 = predicate_total(false), exact0 = predicate_total(true);
  Engine& engine = *eng;
  engine.run();
  // Stage 4's verdict (the second thread goes on serving the engine's shares: the output's)
  if (beside_thread) check.checked.get_future().wait();
  else second.join();
  if (check.classify_error) std::rethrow_exception(check.classify_error);
  if (check.error) std::rethrow_exception(check.error);
  if (two) {
    // the copies' originals, no longer read
    std::vector<double>().swap(plc.xyz);
    std::vector<PlcFacet>().swap(plc.facets);
    for (PlcEdge& E : rel.edges) std::vector<int32_t>().swap(E.facets);
  }
  if (two && check.result.status != PlcStatus::Ok) {
    *out = Mesh3DOutput();
    out->error = check.result;
    return out->error.status;
  }
  // (the edge meshes and the store are gone after write_output)
  const int64_t unsplittable = engine.edge_meshes().unsplittable_count();
  const int64_t small_pairs = engine.features().num_small_pairs(), acute = engine.features().num_acute();
  const int64_t inexact_steiner = engine.store().inexact_steiner();
  write_output(engine, in, rel, out);
  jobs.close();
  second.join();
  out->complete = engine.complete();
  out->stop_reason = engine.complete() ? "complete" : engine.stop_reason();
  const EngineStats& es = engine.stats();
  Mesh3DStats& st = out->stats;
  st.input_vertices = es.vertices[0];
  st.segment_vertices = es.vertices[1];
  st.face_vertices = es.vertices[2];
  st.volume_vertices = es.vertices[3];
  for (int d = 0; d < 4; ++d) {
    st.provisional_attempts[d] = es.provisional_attempts[d];
    st.provisional_rejections[d] = es.provisional_rejections[d];
  }
  st.queue_pushes = engine.queue_pushes();
  st.queue_stale = es.queue_stale;
  st.unsplittable_segments = unsplittable;
  st.small_angle_pairs = small_pairs;
  st.acute_vertices = acute;
  st.inexact_steiner = inexact_steiner;
  st.final_relabels = es.final_relabels;
  st.terminator_rechecks = es.terminator_rechecks;
  st.misplaced_centres = es.misplaced_centres;
  st.predicate_calls = predicate_total(false) - calls0;
  st.predicate_exact = predicate_total(true) - exact0;
  st.seconds_conforming = es.seconds_conforming;
  st.seconds_refining = es.seconds_refining;
  st.self_check = engine.self_check();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return PlcStatus::Ok;
}

}  // namespace incremesh
