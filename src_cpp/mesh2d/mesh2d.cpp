// incremesh: the 2D mesher's front door (mesh2d.hpp): the PSLG is checked (pslg2d_check.hpp),
// handed to the refinement engine as a dimension-2 input, and the engine's meshes are read
// back into Mesh2DOutput.
#include "mesh2d/mesh2d.hpp"

#include <chrono>

#include "mesh2d/pslg2d_check.hpp"
#include "refine/engine.hpp"

namespace incremesh {

namespace {

uint64_t predicate_total(bool exact) {
  uint64_t n = 0;
  for (int k = 0; k < static_cast<int>(Pred::Count); ++k) n += exact ? g_pred_stats[k].exact : g_pred_stats[k].calls;
  return n;
}

void write_output(const Engine& eng, const Mesh2DInput& in, Mesh2DOutput* out) {
  const PointStore& ps = eng.store();
  const VertexTable& vt = eng.vertices();
  const FaceMesh& fm = eng.face(0);
  const Triangulation2D& T = fm.tri();
  const int nv = ps.size();
  std::vector<int32_t> newid(static_cast<size_t>(nv), -1);
  std::vector<uint8_t> used(static_cast<size_t>(nv), 0);
  for (int t = 0; t < T.num_slots(); ++t)
    if (T.is_alive(t) && !T.is_ghost(t) && fm.label(t) >= 0)
      for (int i = 0; i < 3; ++i) used[static_cast<size_t>(T.vertex(t, i))] = 1;
  const auto& edges = eng.features().edges();
  int k = 0;
  for (int v = 0; v < nv; ++v) {
    const VertexRole r = vt.role(v);
    const bool keep = r == VertexRole::Input || (r == VertexRole::Segment && vt.in_top(v)) ||
                      (r == VertexRole::Volume && vt.in_top(v) && used[static_cast<size_t>(v)]);
    if (!keep) continue;
    newid[static_cast<size_t>(v)] = k++;
    out->xy.push_back(ps.coords(v)[0]);
    out->xy.push_back(ps.coords(v)[1]);
    out->kind.push_back(r == VertexRole::Input ? 0 : (r == VertexRole::Segment ? 1 : 2));
    if (r == VertexRole::Segment) {
      const int s = vt.edge(v);
      const int v0 = edges[static_cast<size_t>(s)].v0, v1 = edges[static_cast<size_t>(s)].v1;
      const SegParam m = vt.param(v);
      out->vseg.push_back(s);
      out->vseg_ab.push_back(m.e == 0 ? v0 : v1);
      out->vseg_ab.push_back(m.e == 0 ? v1 : v0);
      out->vseg_s.push_back(m.s);
      out->vseg_t.push_back(m.e == 0 ? m.s : 1.0 - m.s);
    } else {
      out->vseg.push_back(-1);
      out->vseg_ab.push_back(-1);
      out->vseg_ab.push_back(-1);
      out->vseg_s.push_back(0.0);
      out->vseg_t.push_back(0.0);
    }
  }
  for (int t = 0; t < T.num_slots(); ++t) {
    if (!T.is_alive(t) || T.is_ghost(t) || fm.label(t) < 0) continue;
    const int idx = static_cast<int>(out->triangles.size() / 3);
    for (int i = 0; i < 3; ++i) out->triangles.push_back(newid[static_cast<size_t>(T.vertex(t, i))]);
    const int label = fm.label(t);
    out->tri_region.push_back(label);
    out->tri_attribute.push_back(label > 0 ? in.regions[static_cast<size_t>(label - 1)].attribute : 0.0);
    const int why = eng.unrefined_reason_top(t);
    if (why != 0) {
      out->unrefined.push_back(idx);
      out->unrefined_reason.push_back(static_cast<int8_t>(why));
    }
  }
  for (const InputEdge& e : edges) {
    out->segments.push_back(e.v0);
    out->segments.push_back(e.v1);
  }
  const EdgeMeshes& em = eng.edge_meshes();
  for (int id = 0; id < em.size(); ++id) {
    if (!em.alive(id)) continue;
    out->subsegments.push_back(newid[static_cast<size_t>(em.sub(id).a)]);
    out->subsegments.push_back(newid[static_cast<size_t>(em.sub(id).b)]);
    out->subsegment_ids.push_back(em.sub(id).edge);
  }
}

}  // namespace

Mesh2DStatus mesh2d(const Mesh2DInput& in, const Mesh2DOptions& opt, Mesh2DOutput* out) {
  *out = Mesh2DOutput();
  const Mesh2DStatus s = check_pslg2d(in, out);
  if (s != Mesh2DStatus::Ok) return s;
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t calls0 = predicate_total(false), exact0 = predicate_total(true);
  EngineInput ein;
  ein.dim = 2;
  ein.xyz = in.xy;
  for (size_t k = 0; k + 1 < in.segments.size(); k += 2) ein.edges.push_back({in.segments[k], in.segments[k + 1], {}, {}});
  ein.holes = in.holes;
  for (const Region2D& r : in.regions) {
    EngineRegion er;
    er.x[0] = r.x;
    er.x[1] = r.y;
    er.attribute = r.attribute;
    er.max_size = r.max_area;
    ein.regions.push_back(er);
  }
  EngineOptions eo;
  eo.dim = 2;
  eo.top_radius_edge = opt.max_radius_edge;
  eo.max_size = opt.max_area;
  eo.max_steiner = opt.max_steiner;
  eo.time_limit = opt.time_limit;
  eo.small_angle_deg = opt.small_angle_deg;
  eo.convex_hull = opt.convex_hull;
  eo.offcenters = opt.offcenters;
  eo.self_check = opt.self_check;
  eo.rounded_points = opt.rounded_points;
  Engine eng(std::move(ein), eo);
  eng.run();
  const int64_t inexact_steiner = eng.store().inexact_steiner();
  write_output(eng, in, out);
  out->complete = eng.complete();
  out->stop_reason = eng.complete() ? "complete" : eng.stop_reason();
  const EngineStats& es = eng.stats();
  Mesh2DStats& st = out->stats;
  st.input_vertices = es.vertices[0];
  st.segment_vertices = es.vertices[1];
  st.interior_vertices = es.vertices[3];
  st.provisional_attempts = es.provisional_attempts[2];
  st.provisional_aborts = es.provisional_rejections[2];
  st.queue_pushes = eng.queue_pushes();
  st.queue_stale = es.queue_stale;
  st.remarks = es.remarks;
  st.unsplittable_segments = eng.edge_meshes().unsplittable_count();
  st.small_angle_pairs = eng.features().num_small_pairs();
  st.acute_vertices = eng.features().num_acute();
  st.predicate_calls = predicate_total(false) - calls0;
  st.predicate_exact = predicate_total(true) - exact0;
  st.inexact_steiner = inexact_steiner;
  st.self_check = eng.self_check();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out->status = Mesh2DStatus::Ok;
  return Mesh2DStatus::Ok;
}

}  // namespace incremesh
