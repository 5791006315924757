/* The helicopter's takeoff plan (hover -> cruise -> ascend) run by the exported guards of
 * `switchyard export apps/helicopter/helicopter.toml --plan PLAN.json --lang c --dynamics`
 * against a simple simulation: each mode's linear closed-loop error dynamics (disturbance
 * zero), integrated with RK4 at 1 ms, one supervisor step per millisecond (docs/supervisor.md).
 *
 * Usage: takeoff RULE X0...   RULE: first-entry | after-entry-time; X0: SY_STATE_DIM numbers.
 * Prints each switch; exit 0 when the plan's last step is reached with the state never proven
 * outside the active mode's constraints and never overdue, 1 otherwise, 2 for bad usage. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sy_guards.h"
#include "sy_guards_dynamics.h"

static void rk4(uint32_t mode, const double* r, double* x, double h) {
  double k1[SY_STATE_DIM], k2[SY_STATE_DIM], k3[SY_STATE_DIM], k4[SY_STATE_DIM], y[SY_STATE_DIM];
  uint32_t i;
  sy_error_rate(mode, r, x, k1);
  for (i = 0; i < SY_STATE_DIM; ++i) y[i] = x[i] + 0.5 * h * k1[i];
  sy_error_rate(mode, r, y, k2);
  for (i = 0; i < SY_STATE_DIM; ++i) y[i] = x[i] + 0.5 * h * k2[i];
  sy_error_rate(mode, r, y, k3);
  for (i = 0; i < SY_STATE_DIM; ++i) y[i] = x[i] + h * k3[i];
  sy_error_rate(mode, r, y, k4);
  for (i = 0; i < SY_STATE_DIM; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

int main(int argc, char** argv) {
  double x[SY_STATE_DIM];
  const double h = 1e-3, t_max = 400.0;
  double t = 0.0;
  long steps = 0;
  int rule, start, failed = 0;
  uint32_t i;
  sy_plan_executor ex;
  if (argc != 2 + (int)SY_STATE_DIM || SY_PLAN_LENGTH < 1u) {
    fprintf(stderr, "usage: takeoff first-entry|after-entry-time X0 (%u numbers)\n", SY_STATE_DIM);
    return 2;
  }
  rule = strcmp(argv[1], "after-entry-time") == 0 ? SY_AFTER_ENTRY_TIME : SY_FIRST_ENTRY;
  for (i = 0; i < SY_STATE_DIM; ++i) x[i] = strtod(argv[2 + i], 0);
  start = sy_plan_reset(&ex, rule, 0.0, x);
  printf("t = %8.3f s  start in %s: x0 %s its initial set\n", t, sy_mode_name(sy_plan_mode(0)),
         start == SY_INSIDE ? "inside" : "NOT proven inside");
  if (start != SY_INSIDE) return 1;
  while (t < t_max) {
    const sy_plan_report rep = sy_plan_step(&ex, t, x);
    if (rep.switched)
      printf("t = %8.3f s  switch to %s (step %u)\n", t, sy_mode_name(sy_plan_mode(rep.step)), rep.step);
    if (rep.constraints == SY_OUTSIDE) {
      printf("t = %8.3f s  the state left the constraints of %s\n", t, sy_mode_name(sy_plan_mode(rep.step)));
      failed = 1;
      break;
    }
    if (rep.overdue) {
      printf("t = %8.3f s  overdue in %s: past t* without the guard\n", t, sy_mode_name(sy_plan_mode(rep.step)));
      failed = 1;
      break;
    }
    if (rep.refusal == SY_LAST_STEP) break;
    rk4(sy_plan_mode(ex.step), sy_plan_reference(ex.step), x, h);
    t = (double)(++steps) * h;
  }
  if (!failed && ex.step + 1u == SY_PLAN_LENGTH) {
    printf("reached %s at t = %.3f s after %ld supervisor steps\n", sy_mode_name(sy_plan_mode(ex.step)), t, steps);
    return 0;
  }
  if (!failed) printf("did not reach the last step by t = %.0f s\n", t_max);
  return 1;
}
