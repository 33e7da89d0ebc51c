// AssimpNumberFix: see assimp_number_fix.h.
#include "core/import/assimp_number_fix.h"

// assimp's number parser is used from its header alone: this process never links
// assimp (only the import worker does). Its one logging call (a warning on integer
// overflow, where it returns 0 all the same) would need the library's logger, so it
// is compiled out here.
#include <assimp/DefaultLogger.hpp>
#undef ASSIMP_LOG_WARN
#define ASSIMP_LOG_WARN(...) ((void)0)
#include <assimp/fast_atof.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>

namespace quadgrasp {
namespace {

// fast_atof throws its ExceptionType on a bad number; assimp does not export the
// constructor of its own, so give it one of ours (the pre-checks have validated the
// numbers already: this is a formality).
struct NotANumber : std::runtime_error {
  template <class... Parts>
  explicit NotANumber(Parts&&...) : std::runtime_error("not a number") {}
};

float positive_zero(float x) {
  return x == 0 ? 0.0f : x;
}

struct Both {
  float assimp, exact;
};

std::optional<Both> parse(std::string_view token, bool doubles) {
  char text[64];  // fast_atof wants a terminated string
  if (token.empty() || token.size() >= sizeof text) return std::nullopt;
  std::memcpy(text, token.data(), token.size());
  text[token.size()] = '\0';
  const char* digits = text[0] == '+' ? text + 1 : text;  // from_chars takes no '+'
  const char* end = text + token.size();
  Both out;
  try {
    if (doubles) {
      double a = 0, e = 0;
      Assimp::fast_atoreal_move<double, NotANumber>(text, a);
      if (std::from_chars(digits, end, e).ptr != end) return std::nullopt;
      out = {static_cast<float>(a), static_cast<float>(e)};
    } else {
      float a = 0, e = 0;
      Assimp::fast_atoreal_move<float, NotANumber>(text, a);
      if (std::from_chars(digits, end, e).ptr != end) return std::nullopt;
      out = {a, e};
    }
  } catch (const NotANumber&) {
    return std::nullopt;
  }
  if (!std::isfinite(out.assimp) || !std::isfinite(out.exact)) return std::nullopt;
  // "-0" is 0: the worker's node transform (1·x + 0·y + 0·z + 0) already turns -0 into
  // +0 in every corner, and the canonical form welds the two. Keyed with its sign, a
  // vertex like (-0, 4.90962993e-05, 0.01) would never find its corner again.
  out.assimp = positive_zero(out.assimp);
  out.exact = positive_zero(out.exact);
  return out;
}

// Bitwise order (keys hold no -0: see parse()).
template <class A>
bool bits_less(const A& a, const A& b) {
  for (int k = 0; k < 3; ++k) {
    const auto x = std::bit_cast<uint32_t>(a[k]), y = std::bit_cast<uint32_t>(b[k]);
    if (x != y) return x < y;
  }
  return false;
}
template <class A>
bool bits_equal(const A& a, const A& b) {
  return !bits_less(a, b) && !bits_less(b, a);
}

}  // namespace

void AssimpNumberFix::add_vertex(std::string_view x, std::string_view y, std::string_view z,
                                 bool doubles) {
  const std::optional<Both> p[3] = {parse(x, doubles), parse(y, doubles), parse(z, doubles)};
  if (!p[0] || !p[1] || !p[2]) return;
  const Floats assimp{p[0]->assimp, p[1]->assimp, p[2]->assimp};
  const Floats exact{p[0]->exact, p[1]->exact, p[2]->exact};
  if (!bits_equal(assimp, exact)) fixes_.emplace_back(assimp, exact);
}

void AssimpNumberFix::apply(std::vector<Eigen::Vector3d>& corners) {
  if (fixes_.empty()) return;
  std::sort(fixes_.begin(), fixes_.end(), [](const auto& a, const auto& b) {
    return bits_less(a.first, b.first) ||
           (bits_equal(a.first, b.first) && bits_less(a.second, b.second));
  });
  fixes_.erase(std::unique(fixes_.begin(), fixes_.end(),
                           [](const auto& a, const auto& b) {
                             return bits_equal(a.first, b.first) && bits_equal(a.second, b.second);
                           }),
               fixes_.end());
  // Now a key that appears twice names two different exact vertices: drop it.
  std::vector<std::pair<Floats, Floats>> unambiguous;
  unambiguous.reserve(fixes_.size());
  for (size_t i = 0; i < fixes_.size();) {
    size_t j = i + 1;
    while (j < fixes_.size() && bits_equal(fixes_[j].first, fixes_[i].first)) ++j;
    if (j == i + 1) unambiguous.push_back(fixes_[i]);
    i = j;
  }
  fixes_.swap(unambiguous);

  for (Eigen::Vector3d& p : corners) {
    const Floats key{positive_zero(static_cast<float>(p.x())),
                     positive_zero(static_cast<float>(p.y())),
                     positive_zero(static_cast<float>(p.z()))};
    // Text formats place no node transform, so every corner is exactly a float.
    if (key[0] != p.x() || key[1] != p.y() || key[2] != p.z()) continue;
    const auto it =
        std::lower_bound(fixes_.begin(), fixes_.end(), key,
                         [](const auto& f, const Floats& k) { return bits_less(f.first, k); });
    if (it != fixes_.end() && bits_equal(it->first, key))
      p = Eigen::Vector3d(it->second[0], it->second[1], it->second[2]);
  }
}

}  // namespace quadgrasp
