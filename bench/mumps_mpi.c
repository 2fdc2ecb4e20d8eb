/* Parallel MUMPS (Debian libmumps-dev, MPI) on the system dumped by solver_orderings: how much the
 * factorization of the paper-size saddle-point system gains from 2 MPI ranks. A separate
 * executable: the parallel and the sequential MUMPS define the same symbols, so this must not
 * link moldfill_lib. Measurement only, not part of the program or of ctest.
 *
 * Build (by hand, from the repository root):
 *   mpicc -O2 -Wall -Wextra bench/mumps_mpi.c -o build-mpi/mumps_mpi -ldmumps -lmumps_common -lopenblas
 * Input (written by BENCH_DUMP=build-mpi/paper build-mpi/solver_orderings 400 40 450 ND 1):
 *   build-mpi/paper.bin, format in bench/solver_orderings.cpp (dump_system).
 * Run:
 *   OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 mpirun --allow-run-as-root --oversubscribe -np 2 \
 *     build-mpi/mumps_mpi build-mpi/paper.bin [repetitions=7] [orderings=ND,QAMD]
 *
 * Rank 0 holds the whole matrix (centralized assembled input, ICNTL(5)=0, ICNTL(18)=0), PAR=1
 * (rank 0 works too), SYM=2, and the ICNTL of src/linalg/DirectSolver.cpp: ICNTL(12)=1,
 * ICNTL(14)=60 (doubled on INFOG(1) = -8/-9, as there), ordering ND = our nested dissection as
 * PERM_IN (ICNTL(7)=1) or QAMD (ICNTL(7)=6); ICNTL(28)=1 (sequential ordering). Every repetition
 * is analysis (JOB=1), factorization (JOB=2) and solve (JOB=3), each timed with MPI_Wtime between
 * barriers. Checks: ||Ax-b||/||b|| from the symmetric COO (< 1e-8 required) and the difference
 * from the sequential program's solution stored in the dump. */
#include <dmumps_c.h>
#include <math.h>
#include <mpi.h>
#include <stdint.h>
#include <sys/mman.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int openblas_get_num_threads(void);

#define ICNTL(k) icntl[(k)-1]
#define INFOG(k) infog[(k)-1]
#define RINFOG(k) rinfog[(k)-1]

typedef struct {
  int32_t n;
  int64_t nnz;
  int32_t *irn, *jcn, *perm;
  double *a, *rhs, *x_seq;
} Dump;

static void die(const char* msg) {
  fprintf(stderr, "mumps_mpi: %s\n", msg);
  MPI_Abort(MPI_COMM_WORLD, 1);
}

static void read_all(FILE* f, void* p, size_t size, size_t count) {
  if (fread(p, size, count, f) != count) die("short read of the dump");
}

static void* xmalloc(size_t bytes) {
  void* p = malloc(bytes ? bytes : 1);
  if (!p) die("out of memory");
  return p;
}

static Dump read_dump(const char* path) {
  Dump d;
  char magic[8];
  FILE* f = fopen(path, "rb");
  if (!f) die("cannot open the dump");
  read_all(f, magic, 1, 8);
  if (memcmp(magic, "MFDUMP1", 8) != 0) die("not a MFDUMP1 file");
  read_all(f, &d.n, sizeof d.n, 1);
  read_all(f, &d.nnz, sizeof d.nnz, 1);
  if (d.n <= 0 || d.nnz <= 0) die("bad sizes in the dump");
  d.irn = xmalloc(sizeof(int32_t) * (size_t)d.nnz);
  d.jcn = xmalloc(sizeof(int32_t) * (size_t)d.nnz);
  d.a = xmalloc(sizeof(double) * (size_t)d.nnz);
  d.rhs = xmalloc(sizeof(double) * (size_t)d.n);
  d.perm = xmalloc(sizeof(int32_t) * (size_t)d.n);
  d.x_seq = xmalloc(sizeof(double) * (size_t)d.n);
  read_all(f, d.irn, sizeof(int32_t), (size_t)d.nnz);
  read_all(f, d.jcn, sizeof(int32_t), (size_t)d.nnz);
  read_all(f, d.a, sizeof(double), (size_t)d.nnz);
  read_all(f, d.rhs, sizeof(double), (size_t)d.n);
  read_all(f, d.perm, sizeof(int32_t), (size_t)d.n);
  read_all(f, d.x_seq, sizeof(double), (size_t)d.n);
  fclose(f);
  for (int64_t k = 0; k < d.nnz; ++k)
    if (d.irn[k] < 1 || d.jcn[k] < d.irn[k] || d.jcn[k] > d.n) die("entry outside the upper triangle");
  return d;
}

/* ||A x - b|| / ||b|| with A the symmetric matrix whose upper triangle is the COO (duplicates sum). */
static double residual(const Dump* d, const double* x) {
  double* y = calloc((size_t)d->n, sizeof(double));
  double rr = 0, bb = 0;
  if (!y) die("out of memory");
  for (int64_t k = 0; k < d->nnz; ++k) {
    const int i = d->irn[k] - 1, j = d->jcn[k] - 1;
    y[i] += d->a[k] * x[j];
    if (i != j) y[j] += d->a[k] * x[i];
  }
  for (int i = 0; i < d->n; ++i) {
    rr += (y[i] - d->rhs[i]) * (y[i] - d->rhs[i]);
    bb += d->rhs[i] * d->rhs[i];
  }
  free(y);
  return sqrt(rr / bb);
}

static double rel_diff(const double* x, const double* y, int n) {
  double dd = 0, yy = 0;
  for (int i = 0; i < n; ++i) {
    dd += (x[i] - y[i]) * (x[i] - y[i]);
    yy += y[i] * y[i];
  }
  return sqrt(dd / yy);
}

static int cmp_double(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static double median(const double* v, int n) {
  double* s = xmalloc(sizeof(double) * (size_t)n);
  double m;
  memcpy(s, v, sizeof(double) * (size_t)n);
  qsort(s, (size_t)n, sizeof(double), cmp_double);
  m = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
  free(s);
  return m;
}

static double minimum(const double* v, int n) {
  double m = v[0];
  for (int i = 1; i < n; ++i) m = v[i] < m ? v[i] : m;
  return m;
}

static void run_mumps(DMUMPS_STRUC_C* id, int job, const char* what) {
  id->job = job;
  dmumps_c(id);
  if (id->INFOG(1) < 0) {
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0)
      fprintf(stderr, "MUMPS %s failed: INFOG(1) = %d, INFOG(2) = %d\n", what, id->INFOG(1), id->INFOG(2));
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
}

/* MUMPS_KNOBS="c1=0,c4=1e-10,i10=3": extra CNTL(k) / ICNTL(k) settings, as MOLDFILL_MUMPS does
 * for the program (src/linalg/DirectSolver.cpp). */
static void apply_knobs(DMUMPS_STRUC_C* id) {
  const char* env = getenv("MUMPS_KNOBS");
  char buf[256];
  if (!env || !*env) return;
  strncpy(buf, env, sizeof buf - 1);
  buf[sizeof buf - 1] = 0;
  for (char* kv = strtok(buf, ","); kv; kv = strtok(NULL, ",")) {
    const int k = atoi(kv + 1);
    const char* eq = strchr(kv, '=');
    if (!eq || k < 1) continue;
    if (kv[0] == 'i') id->icntl[k - 1] = atoi(eq + 1);
    if (kv[0] == 'c') id->cntl[k - 1] = atof(eq + 1);
  }
}

/* MUMPS_WK=2 (default): the factorization workspace is ours on transparent huge pages, as in
 * src/linalg/DirectSolver.cpp (each rank sizes its own from its INFO(8) and ICNTL(14));
 * MUMPS_WK=0: MUMPS allocates it. */
static double* wk = NULL;
static long long wk_size = 0;
static void provide_workspace(DMUMPS_STRUC_C* id) {
  const char* e = getenv("MUMPS_WK");
  const long long need = id->info[7] >= 0 ? id->info[7] : -1000000LL * id->info[7];
  const long long want = need + need * id->ICNTL(14) / 100;
  const size_t huge = (size_t)1 << 21;
  size_t bytes;
  if (e && atoi(e) == 0) return;
  if (wk_size < want) {
    free(wk);
    bytes = ((size_t)want * sizeof(double) + huge - 1) / huge * huge;
    wk = aligned_alloc(huge, bytes);
    if (!wk) die("out of memory (workspace)");
    madvise(wk, bytes, MADV_HUGEPAGE);
    wk_size = want;
  }
  id->wk_user = wk;
  id->lwk_user = (MUMPS_INT)wk_size;
}

int main(int argc, char** argv) {
  int rank, size, reps;
  const char* orderings;
  Dump d;
  double* x = NULL;
  char list[256];
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (argc < 2) {
    if (rank == 0) fprintf(stderr, "usage: mumps_mpi dump.bin [repetitions=7] [orderings=ND,QAMD]\n");
    MPI_Finalize();
    return 1;
  }
  reps = argc > 2 ? atoi(argv[2]) : 7;
  if (reps < 1 || reps > 1000) die("repetitions out of range");
  orderings = argc > 3 ? argv[3] : "ND,QAMD";
  memset(&d, 0, sizeof d);
  if (rank == 0) {
    const double t0 = MPI_Wtime();
    d = read_dump(argv[1]);
    x = xmalloc(sizeof(double) * (size_t)d.n);
    printf("dump %s: n = %d, nnz = %lld (read in %.2f s); %d MPI rank(s), OpenBLAS threads %d\n", argv[1],
           d.n, (long long)d.nnz, MPI_Wtime() - t0, size, openblas_get_num_threads());
    printf("%-5s %3s %3s %9s %9s %9s %7s %8s %8s %6s %6s %10s %10s\n", "ord", "np", "rep", "analysis",
           "factor", "solve", "GFlop", "delayed", "negpiv", "MBmax", "MBsum", "residual", "vs_seq");
    fflush(stdout);
  }
  snprintf(list, sizeof list, "%s", orderings);
  for (char* ord = strtok(list, ","); ord; ord = strtok(NULL, ",")) {
    const int user = strcmp(ord, "ND") == 0;
    double *ta = xmalloc(sizeof(double) * (size_t)reps), *tf = xmalloc(sizeof(double) * (size_t)reps),
           *ts = xmalloc(sizeof(double) * (size_t)reps);
    double gflop = 0, worst_res = 0, worst_diff = 0;
    long delayed = 0;
    DMUMPS_STRUC_C id;
    if (!user && strcmp(ord, "QAMD") != 0) die("orderings: ND or QAMD");
    memset(&id, 0, sizeof id);
    id.comm_fortran = (MUMPS_INT)MPI_Comm_c2f(MPI_COMM_WORLD);
    id.par = 1;
    id.sym = 2;
    run_mumps(&id, -1, "initialization");
    id.ICNTL(1) = -1; /* as in DirectSolver.cpp: no output streams */
    id.ICNTL(2) = -1;
    id.ICNTL(3) = -1;
    id.ICNTL(4) = 0;
    id.ICNTL(5) = 0;  /* assembled input */
    id.ICNTL(18) = 0; /* centralized on rank 0 */
    id.ICNTL(7) = user ? 1 : 6;
    id.ICNTL(12) = 1;
    id.ICNTL(14) = 60;
    id.ICNTL(28) = 1; /* sequential ordering (PERM_IN / QAMD) */
    apply_knobs(&id);
    if (rank == 0) {
      id.n = d.n;
      id.nnz = d.nnz;
      id.irn = d.irn;
      id.jcn = d.jcn;
      id.a = d.a;
      id.perm_in = user ? d.perm : NULL;
    }
    for (int r = 0; r < reps; ++r) {
      double t0, res = 0, diff = 0;
      MPI_Barrier(MPI_COMM_WORLD);
      t0 = MPI_Wtime();
      run_mumps(&id, 1, "analysis");
      MPI_Barrier(MPI_COMM_WORLD);
      ta[r] = MPI_Wtime() - t0;
      t0 = MPI_Wtime();
      for (int attempt = 0;; ++attempt) { /* DirectSolver.cpp: relax the workspace and retry */
        provide_workspace(&id);
        id.job = 2;
        dmumps_c(&id);
        if ((id.INFOG(1) == -8 || id.INFOG(1) == -9) && attempt < 4) {
          id.ICNTL(14) *= 2;
          continue;
        }
        break;
      }
      if (id.INFOG(1) < 0) {
        if (rank == 0)
          fprintf(stderr, "MUMPS factorization failed: INFOG(1) = %d, INFOG(2) = %d\n", id.INFOG(1),
                  id.INFOG(2));
        MPI_Abort(MPI_COMM_WORLD, 2);
      }
      MPI_Barrier(MPI_COMM_WORLD);
      tf[r] = MPI_Wtime() - t0;
      if (rank == 0) {
        memcpy(x, d.rhs, sizeof(double) * (size_t)d.n);
        id.rhs = x;
        id.nrhs = 1;
        id.lrhs = d.n;
      }
      MPI_Barrier(MPI_COMM_WORLD);
      t0 = MPI_Wtime();
      run_mumps(&id, 3, "solve");
      MPI_Barrier(MPI_COMM_WORLD);
      ts[r] = MPI_Wtime() - t0;
      gflop = id.RINFOG(3) / 1e9;
      delayed = id.INFOG(13);
      if (rank == 0) {
        res = residual(&d, x);
        diff = rel_diff(x, d.x_seq, d.n);
        worst_res = res > worst_res ? res : worst_res;
        worst_diff = diff > worst_diff ? diff : worst_diff;
        printf(
            "%-5s %3d %3d %9.3f %9.3f %9.3f %7.3f %8d %8d %6d %6d %10.2e %10.2e  INFOG(1)=%d ICNTL(14)=%d\n",
            ord, size, r + 1, ta[r], tf[r], ts[r], gflop, id.INFOG(13), id.INFOG(12), id.INFOG(21),
            id.INFOG(22), res, diff, id.INFOG(1), id.ICNTL(14));
        fflush(stdout);
      }
    }
    if (rank == 0)
      printf(
          "RESULT ord=%s np=%d reps=%d analysis_med=%.3f factor_med=%.3f factor_min=%.3f solve_med=%.3f "
          "gflop=%.3f delayed=%ld residual_max=%.2e vs_seq_max=%.2e %s\n",
          ord, size, reps, median(ta, reps), median(tf, reps), minimum(tf, reps), median(ts, reps), gflop,
          delayed, worst_res, worst_diff, worst_res < 1e-8 ? "OK" : "RESIDUAL-TOO-LARGE");
    fflush(stdout);
    run_mumps(&id, -2, "termination");
    free(wk), wk = NULL, wk_size = 0;
    free(ta), free(tf), free(ts);
  }
  if (rank == 0) {
    free(d.irn), free(d.jcn), free(d.a), free(d.rhs), free(d.perm), free(d.x_seq), free(x);
  }
  MPI_Finalize();
  return 0;
}
