/* Reads the test vectors of `switchyard export --lang c` and checks that the exported C code
 * answers every query exactly as the C++ supervisor did (docs/supervisor.md, "Test vectors").
 * Usage: compare VECTORS_FILE. Exit 0 when all agree, 1 otherwise. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sy_guards.h"

#define MAX_DIM 64

static int read_doubles(FILE* f, double* out, unsigned n) {
  unsigned k;
  char tok[64];
  for (k = 0; k < n; ++k) {
    char* end;
    if (fscanf(f, "%63s", tok) != 1) return 0;
    out[k] = strtod(tok, &end);
    if (*end != '\0') return 0;
  }
  return 1;
}

int main(int argc, char** argv) {
  FILE* f;
  char kind[8];
  unsigned long count = 0, done = 0, mismatches = 0, version = 0;
  double x[MAX_DIM], r1[MAX_DIM], r2[MAX_DIM];
  if (argc != 2) {
    fprintf(stderr, "usage: compare VECTORS_FILE\n");
    return 2;
  }
  f = fopen(argv[1], "r");
  if (!f || fscanf(f, "switchyard-guard-vectors %lu %lu", &version, &count) != 2 || version != 1) {
    fprintf(stderr, "%s: expected a vectors file (switchyard-guard-vectors 1 COUNT)\n", argv[1]);
    return 2;
  }
  if (SY_STATE_DIM > MAX_DIM) return 2;
  while (fscanf(f, "%7s", kind) == 1) {
    unsigned idx = 0;
    int expected = -1, got = -2;
    if (fscanf(f, "%u", &idx) != 1 || idx >= SY_NONE) break;
    if (kind[0] == 'I') {
      if (!read_doubles(f, r1, sy_mode_ref_dim(idx)) || !read_doubles(f, x, SY_STATE_DIM)) break;
      got = sy_initial_membership(idx, r1, x);
    } else if (kind[0] == 'C') {
      if (!read_doubles(f, x, SY_STATE_DIM)) break;
      got = sy_constraint_membership(idx, x);
    } else if (kind[0] == 'T') {
      if (!read_doubles(f, r1, sy_mode_ref_dim(sy_transition_from(idx))) ||
          !read_doubles(f, r2, sy_mode_ref_dim(sy_transition_to(idx))) || !read_doubles(f, x, SY_STATE_DIM))
        break;
      got = sy_check_transition(idx, r1, r2, x);
    } else if (kind[0] == 'P') {
      int rule = 0;
      double t;
      if (fscanf(f, "%d", &rule) != 1 || !read_doubles(f, &t, 1)) break;
      if (!read_doubles(f, x, SY_STATE_DIM)) break;
      got = sy_check_plan_switch(idx, rule, t, x);
    } else {
      break;
    }
    if (fscanf(f, "%d", &expected) != 1) break;
    if (got != expected) {
      if (mismatches < 10) fprintf(stderr, "vector %lu (%s %u): C says %d, C++ said %d\n", done + 1, kind, idx, got, expected);
      ++mismatches;
    }
    ++done;
  }
  fclose(f);
  if (done != count) {
    fprintf(stderr, "%s: read %lu of %lu vectors (malformed line after vector %lu)\n", argv[1], done, count, done);
    return 1;
  }
  printf("%lu vectors, %lu mismatches\n", done, mismatches);
  return mismatches == 0 ? 0 : 1;
}
