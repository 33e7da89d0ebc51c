#include "api/json_limits.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "api/bad_request.h"
#include "core/common/errors.h"

namespace quadgrasp::api {
namespace {

// Builds the DOM from SAX events, checking the limits as it goes. Pointers into the
// stack stay valid: only the innermost open container grows.
class LimitedDomBuilder {
 public:
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  LimitedDomBuilder(Json& root, const JsonLimits& limits) : root_(root), limits_(limits) {}

  bool null() { return scalar(nullptr); }
  bool boolean(bool v) { return scalar(v); }
  bool number_integer(Json::number_integer_t v) {
    if (packed_)
      return packed_number(static_cast<double>(v), true,
                           v >= 0 && v <= std::numeric_limits<int32_t>::max());
    return scalar(v);
  }
  bool number_unsigned(Json::number_unsigned_t v) {
    if (packed_)
      return packed_number(static_cast<double>(v), true,
                           v <= uint64_t(std::numeric_limits<int32_t>::max()));
    return scalar(v);
  }
  bool number_float(Json::number_float_t v, const string_t&) {
    if (!std::isfinite(v))
      bad(path() + ": number out of range (" + std::string(std::isnan(v) ? "NaN" : "overflow") +
          ")");
    if (packed_) return packed_number(v, false, false);
    return scalar(v);
  }
  bool string(string_t& v) {
    if (packed_) packed_wrong("a string");
    return scalar(std::move(v));
  }
  bool binary(binary_t&) { bad(path() + ": binary values are not JSON"); }

  bool start_object(std::size_t) {
    if (packed_) packed_wrong("an object");
    open(Json::object());
    return true;
  }
  bool key(string_t& k) {
    frames_.back().key = std::move(k);
    return true;
  }
  bool end_object() {
    close();
    return true;
  }

  bool start_array(std::size_t) {
    if (packed_) {
      if (packed_in_row_) packed_wrong("an array");
      packed_in_row_ = true;
      packed_col_ = 0;
      return true;
    }
    if (!frames_.empty() && !frames_.back().is_array &&
        (frames_.back().key == "vertices" || frames_.back().key == "faces")) {
      count_value();
      packed_ = true;
      packed_faces_ = frames_.back().key == "faces";
      packed_path_ = path();
      packed_row_ = 0;
      packed_in_row_ = false;
      packed_bytes_.clear();
      return true;
    }
    open(Json::array());
    return true;
  }
  bool end_array() {
    if (packed_) {
      if (packed_in_row_) {
        if (packed_col_ != 3)
          bad(packed_path_ + "[" + std::to_string(packed_row_) + "]: must have 3 entries, not " +
              std::to_string(packed_col_));
        packed_in_row_ = false;
        ++packed_row_;
        return true;
      }
      packed_ = false;
      return scalar(Json::binary(std::move(packed_bytes_),
                                 packed_faces_ ? kPackedFacesSubtype : kPackedVerticesSubtype));
    }
    close();
    return true;
  }

  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 3: ..." -> "parse error at
    // ..."
    if (const size_t end = what.find("] ");
        what.rfind("[json.exception.", 0) == 0 && end != std::string::npos)
      what = what.substr(end + 2);
    bad("the body is not valid JSON: " + what);
  }

 private:
  struct Frame {
    Json* container;
    bool is_array;
    size_t index = 0;  // arrays: entries so far
    std::string key;   // objects: the key of the value being read
  };

  void count_value() {
    if (++values_ > limits_.max_values)
      bad("the JSON body has more than " + std::to_string(limits_.max_values) +
          " values (outside vertices and faces)");
  }

  // Where a new value goes: the root, the next array entry or the current key.
  Json& slot() {
    if (frames_.empty()) return root_;
    Frame& f = frames_.back();
    if (f.is_array) {
      f.container->push_back(nullptr);
      ++f.index;
      return f.container->back();
    }
    return (*f.container)[f.key];
  }

  template <class V>
  bool scalar(V&& v) {
    count_value();
    slot() = Json(std::forward<V>(v));
    return true;
  }

  void open(Json value) {
    count_value();
    if (frames_.size() >= limits_.max_depth)
      bad("the JSON body is nested deeper than " + std::to_string(limits_.max_depth) + " levels");
    const bool is_array = value.is_array();
    Json& s = slot();
    s = std::move(value);
    frames_.push_back({&s, is_array, 0, {}});
  }
  void close() { frames_.pop_back(); }

  // "mesh.vertices[3]" for the value being read.
  std::string path() const {
    std::string p;
    for (size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      if (f.is_array) {
        // An open ancestor was counted when it was placed; the innermost array's next
        // entry is the one being read.
        const bool innermost = i + 1 == frames_.size();
        p += "[" + std::to_string(innermost ? f.index : f.index - 1) + "]";
      } else {
        if (!p.empty()) p += ".";
        p += f.key;
      }
    }
    return p.empty() ? "the body" : p;
  }

  [[noreturn]] void packed_wrong(const char* what) {
    if (!packed_in_row_)
      bad(packed_path_ + "[" + std::to_string(packed_row_) + "]: must be an array of 3 " +
          (packed_faces_ ? "vertex indices" : "numbers") + ", not " + what);
    bad(packed_path_ + "[" + std::to_string(packed_row_) + "][" + std::to_string(packed_col_) +
        "]: must be " + (packed_faces_ ? "an integer vertex index" : "a number") + ", not " + what);
  }

  bool packed_number(double v, bool integral, bool index_ok) {
    if (!packed_in_row_) packed_wrong("a number");
    if (packed_col_ >= 3)
      bad(packed_path_ + "[" + std::to_string(packed_row_) + "]: must have 3 entries, not more");
    if (packed_faces_) {
      if (!integral) packed_wrong("a fraction");
      if (!index_ok)
        bad(packed_path_ + "[" + std::to_string(packed_row_) + "][" + std::to_string(packed_col_) +
            "]: vertex index out of range [0, 2^31)");
      append(static_cast<int32_t>(v));
    } else {
      append(v);
    }
    ++packed_col_;
    return true;
  }
  template <class T>
  void append(T v) {
    const size_t at = packed_bytes_.size();
    packed_bytes_.resize(at + sizeof(T));
    std::memcpy(packed_bytes_.data() + at, &v, sizeof(T));
  }

  Json& root_;
  const JsonLimits& limits_;
  std::vector<Frame> frames_;
  size_t values_ = 0;

  bool packed_ = false, packed_faces_ = false, packed_in_row_ = false;
  std::string packed_path_;
  size_t packed_row_ = 0, packed_col_ = 0;
  std::vector<std::uint8_t> packed_bytes_;
};

template <class Row, class T, std::uint64_t kSubtype>
std::optional<std::vector<Row>> unpack(const Json& j) {
  if (!j.is_binary() || !j.get_binary().has_subtype() || j.get_binary().subtype() != kSubtype)
    return std::nullopt;
  const auto& bytes = j.get_binary();
  std::vector<Row> rows(bytes.size() / (3 * sizeof(T)));
  for (size_t r = 0; r < rows.size(); ++r) {
    T v[3];
    std::memcpy(v, bytes.data() + r * sizeof v, sizeof v);
    rows[r] = Row{v[0], v[1], v[2]};
  }
  return rows;
}

}  // namespace

Json parse_request_json(std::string_view text, const JsonLimits& limits) {
  Json root;
  LimitedDomBuilder builder(root, limits);
  Json::sax_parse(text.begin(), text.end(), &builder);  // throws InputError from the builder
  return root;
}

std::optional<std::vector<Eigen::Vector3d>> packed_vertices(const Json& j) {
  return unpack<Eigen::Vector3d, double, kPackedVerticesSubtype>(j);
}

std::optional<std::vector<Face>> packed_faces(const Json& j) {
  return unpack<Face, int32_t, kPackedFacesSubtype>(j);
}

}  // namespace quadgrasp::api
