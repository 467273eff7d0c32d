#include "experiments/simulator.h"
#include "experiments/inverse_kinematics.h"
#include "model/kinematics.h"
#include <chrono>
#include <cstdio>
#include <cstdlib>
using namespace lwr;
int main(int argc, char** argv) {
  Scenario sc;
  const LwrParameters p = loadLwrParameters(defaultModelFile());
  const Model m = buildModel(p);
  double x0 = argc > 1 ? atof(argv[1]) : 0.55, z0 = argc > 2 ? atof(argv[2]) : 0.35;
  Mat3 Rdown; Rdown << 1,0,0, 0,-1,0, 0,0,-1;
  Vec7 seed; seed << -0.3, -0.4, 0.0, 1.6, 0.0, -0.9, 0.0;
  if (argc > 10) for (int i = 0; i < 7; ++i) seed[i] = atof(argv[4 + i]);
  IkResult ik = solveFlangePose(m, Vec3(x0, -0.445, z0), Rdown, seed);
  std::printf("ik conv %d it %d q:", ik.converged, ik.iterations); for (int i=0;i<7;++i) std::printf(" %.4f", ik.q[i]); std::printf("\n");
  sc.q_initial_rad = ik.q;
  sc.obstacle_enabled = argc > 3 && atoi(argv[3]) == 1;
  if (getenv("SPHERE")) { sscanf(getenv("SPHERE"), "%lf,%lf,%lf", &sc.obstacle_center_m[0], &sc.obstacle_center_m[1], &sc.obstacle_center_m[2]); }
  if (getenv("QUIET")) { SimulationStats st2; RunResult r = simulateRun(sc, p, p, &st2); double mf=0; size_t kf=0; for (size_t k=0;k<r.numTicks();++k){double f=r.contact_force_total[k].norm(); if(f>mf){mf=f;kf=k;}} std::printf("%s peak %.1f N t=%.3f link %d events:", getenv("SPHERE"), mf, r.t[kf], r.contact_link[kf]); for (auto& e: r.events) std::printf(" %.3f%c%d", e.t_s, e.kind=="contact_onset"?'+':'-', e.index); std::printf("\n"); return 0; }
  SimulationStats st;
  auto t0 = std::chrono::steady_clock::now();
  RunResult r = simulateRun(sc, p, p, &st);
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("status %s ticks %zu steps %ld real %ld events %ld wall %.3f s\n", r.status.c_str(), r.numTicks(), st.steps, st.realizations, st.contact_events, wall);
  double maxf = 0, maxe = 0, maxo = 0; size_t kf = 0;
  for (size_t k = 0; k < r.numTicks(); ++k) { double f = r.contact_force_total[k].norm(); if (f > maxf) { maxf = f; kf = k; } maxe = std::max(maxe, r.e_pos[k].norm()); maxo = std::max(maxo, r.e_ori[k].norm()); }
  std::printf("peak force %.2f N at t=%.3f link %d, max pos err %.3e m, max ori err %.3e, final %.2e\n", maxf, r.t[kf], r.contact_link[kf], maxe, maxo, r.e_pos.back().norm());
  for (auto& e : r.events) std::printf("  %.5f %s link %d\n", e.t_s, e.kind.c_str(), e.index);
  Data d;
  for (size_t k = 0; k < r.numTicks(); k += 50) {
    forwardKinematics(m, d, r.q[k]);
    Pose e = linkPose(m, d, 2), w = linkPose(m, d, 4);
    std::printf("t %.2f flange %.3f %.3f %.3f elbow %.3f %.3f %.3f wrist %.3f %.3f %.3f qd %.2f\n", r.t[k], r.x[k][0], r.x[k][1], r.x[k][2], e.p[0], e.p[1], e.p[2], w.p[0], w.p[1], w.p[2], r.qd[k].cwiseAbs().maxCoeff());
  }
}
