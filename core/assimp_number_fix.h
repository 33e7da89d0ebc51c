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
