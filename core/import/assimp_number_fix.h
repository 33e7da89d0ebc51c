// Undoing assimp's rounding of text numbers, so a mesh gets one id in every format.
//
// assimp 5.2 reads the numbers of text files (OBJ, OFF, ASCII PLY, ASCII STL) with
// fast_atof, which is not correctly rounded: numbers in exponent notation ("2.4e-18")
// and numbers of 1 or more ("4.778703") often come out one float away from the value
// the text names. Measured on ../shared/meshes: 58 of the 7494 numbers of
// analytic/sphere.obj, 36 of the 1392 of real/rp3d_dumbbell.obj. A binary STL or PLY
// stores the float itself, so without this fix the same mesh sent as OBJ and as STL
// would get different mesh ids (DESIGN §1.1 says it must not).
//
// The pre-checks read every vertex's numbers anyway; they record here what assimp
// makes of each vertex (fast_atof, the very function assimp uses) and what the text
// says (std::from_chars, correctly rounded to float). apply() then puts the exact
// values into the worker's triangles. Only vertices where the two differ are kept.
// Not thread-safe; one per import.
//
// The rule: a decimal in a text file means the float32 nearest to it, the value a
// binary STL or PLY holding that number stores. Not a quantized form (rounding to a
// grid of, say, 1 µm): any grid has boundaries, and two readings one float apart that
// straddle one would still get two ids, while distinct geometry would share one. With
// this rule, %.9g of each float32 (nine digits name a float exactly) gives the float
// itself, so an OBJ, OFF or ASCII PLY printed that way gets its binary STL's id. A file
// printed from float64 with more digits (../shared/meshes/analytic/*.obj) names the
// float nearest to each double: about 1 % of those lie on the other side of a float
// midpoint from the float the STL writer rounded to, so those files are one float
// away at those coordinates, other geometry at the last bit, and get another id.
//
// Zeros are keyed without their sign (the worker's node transform and the canonical
// form make every -0 a +0). OBJ "v x y z w" is corrected when w is 1. Not corrected:
// "v x y z w" with another w, and a file holding both a vertex and its one-float
// neighbour that assimp reads onto it (the correct one cannot be told from the
// misread one by value).
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace quadgrasp {

class AssimpNumberFix {
 public:
  // One vertex's coordinates as written in the file. `doubles`: the file declares them
  // double (a PLY property), which assimp parses as double and then rounds to float.
  void add_vertex(std::string_view x, std::string_view y, std::string_view z, bool doubles = false);

  // Replaces each corner that equals what assimp made of a recorded vertex by that
  // vertex's exact value. A value assimp made of two vertices that differ is left alone
  // (it cannot be told which was meant).
  void apply(std::vector<Eigen::Vector3d>& corners);

  size_t size() const { return fixes_.size(); }

 private:
  using Floats = std::array<float, 3>;
  std::vector<std::pair<Floats, Floats>> fixes_;  // (assimp's value, exact value)
};

}  // namespace quadgrasp
