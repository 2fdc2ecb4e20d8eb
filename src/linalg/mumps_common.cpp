#include "linalg/mumps_common.h"

#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <new>

namespace moldfill::linalg::detail {

void set_common_options(DMUMPS_STRUC_C& id) {
  auto icntl = [&](int k) -> MUMPS_INT& { return id.icntl[k - 1]; };
  icntl(1) = -1;  // no error/diagnostic/global output streams
  icntl(2) = -1;
  icntl(3) = -1;
  icntl(4) = 0;
  icntl(12) = 1;   // usual ordering, no compression/matching
  icntl(14) = 60;  // workspace relaxation (%): delayed pivots of the zero-diagonal rows
  if (const char* env = std::getenv("MOLDFILL_MUMPS")) {
    const std::string s = env;
    std::size_t pos = 0;
    while (pos < s.size()) {
      auto end = s.find(',', pos);
      if (end == std::string::npos) end = s.size();
      const std::string kv = s.substr(pos, end - pos);
      const auto eq = kv.find('=');
      if (eq != std::string::npos && eq > 1) {
        const int k = std::atoi(kv.substr(1, eq - 1).c_str());
        if (kv[0] == 'i' && k >= 1 && k <= 60) icntl(k) = std::atoi(kv.c_str() + eq + 1);
        if (kv[0] == 'c' && k >= 1 && k <= 15) id.cntl[k - 1] = std::atof(kv.c_str() + eq + 1);
      }
      pos = end + 1;
    }
  }
}

std::string failure(int infog1, int infog2, const char* what) {
  if (infog1 >= 0) return {};
  std::string msg = std::string("MUMPS ") + what + " failed: INFOG(1) = " + std::to_string(infog1) +
                    ", INFOG(2) = " + std::to_string(infog2);
  if (infog1 == -10) msg += " (the matrix is numerically singular)";
  if (infog1 == -13)
    msg +=
        " (out of memory: MUMPS could not allocate " +
        (infog2 < 0 ? std::to_string(-static_cast<long long>(infog2)) + " million" : std::to_string(infog2)) +
        " entries; the mesh or particles.collocation_points is too large for the memory available)";
  return msg;
}

void MumpsWorkspace::FreeDeleter::operator()(double* p) const { std::free(p); }

// Size: INFO(8) after the analysis (negative: millions), relaxed by ICNTL(14) %.
// MOLDFILL_MUMPS_WK=0 leaves the workspace to MUMPS, =1 without huge pages (A/B).
void MumpsWorkspace::provide(DMUMPS_STRUC_C& id) {
  static const int mode = [] {
    const char* e = std::getenv("MOLDFILL_MUMPS_WK");
    return e ? std::atoi(e) : 2;
  }();
  if (mode == 0) return;
  const long long need = id.info[7] >= 0 ? id.info[7] : -1000000LL * id.info[7];
  const long long want = need + need * std::max(0, static_cast<int>(id.icntl[13])) / 100;
  if (want <= 0 || want > 2000000000LL) {  // beyond MUMPS_INT: let MUMPS allocate
    id.wk_user = nullptr;
    id.lwk_user = 0;
    return;
  }
  if (size_ < want) {  // uninitialised: only the pages MUMPS touches become resident
    wk_.reset();
    const std::size_t huge = std::size_t{1} << 21;
    const std::size_t bytes = (static_cast<std::size_t>(want) * sizeof(double) + huge - 1) / huge * huge;
    wk_.reset(static_cast<double*>(std::aligned_alloc(huge, bytes)));
    if (!wk_) throw std::bad_alloc();
    if (mode == 2) madvise(wk_.get(), bytes, MADV_HUGEPAGE);  // advice only: failure is harmless
    size_ = want;
  }
  id.wk_user = wk_.get();
  id.lwk_user = static_cast<MUMPS_INT>(size_);
}

void factorize_with_retries(DMUMPS_STRUC_C& id, MumpsWorkspace& wk) {
  for (int attempt = 0;; ++attempt) {
    wk.provide(id);
    id.job = 2;
    dmumps_c(&id);
    if ((id.infog[0] == -8 || id.infog[0] == -9) && attempt < 4) {
      id.icntl[13] *= 2;
      continue;
    }
    break;
  }
}

}  // namespace moldfill::linalg::detail
