#include "capsule/common/angles.hpp"
#include "capsule/geometry/mesh_io.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <assimp/DefaultIOSystem.h>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/input_file.hpp"

namespace capsule::geometry {
namespace {

namespace fs = std::filesystem;

enum class Format { stl, obj, ply, off, gltf, glb };

struct FormatInfo {
  std::string_view extension;
  Format format;
  bool writable;
  const char* assimp_export_id;  ///< nullptr where not writable
  bool carries_parts;
};

// "objnomtl": a material library beside the temporary file would be misnamed after the
// rename, and the mesh has no materials to keep.
constexpr std::array<FormatInfo, 6> kFormats = {{
    {".stl", Format::stl, true, "stlb", false},
    {".obj", Format::obj, true, "objnomtl", true},
    {".ply", Format::ply, true, "plyb", false},
    {".off", Format::off, false, nullptr, false},
    {".gltf", Format::gltf, false, nullptr, true},
    {".glb", Format::glb, true, "glb2", true},
}};

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

const FormatInfo* format_of(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  for (const FormatInfo& f : kFormats)
    if (f.extension == ext) return &f;
  return nullptr;
}

std::string extension_list(bool writable_only) {
  std::string list;
  for (const FormatInfo& f : kFormats) {
    if (writable_only && !f.writable) continue;
    if (!list.empty()) list += ", ";
    list += f.extension;
  }
  return list;
}

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw InputError("mesh file '" + path.string() + "': " + what);
}

// Bounds on what a file may ask of the readers, checked before assimp sees it. A capsule's
// model needs a handful of each; the bounds sit far above that and far below what breaks.
/// Nesting of a glTF's JSON (objects and arrays): assimp's glTF reader recurses per level
/// and overflowed the stack at 200,000; a real glTF nests about a dozen levels.
constexpr int kMaxJsonDepth = 256;
/// Depth of a node hierarchy (glTF's "children", any format's scene graph): assimp builds
/// its node tree recursively and overflowed the stack at 20,000 levels.
constexpr int kMaxNodeDepth = 1000;
/// OBJ `usemtl` statements: assimp opens a mesh record (about 35 kB) per switch, so 60,000
/// lines of a 1-MB file took 2.1 GB; a capsule needs one material per part at most.
constexpr std::size_t kMaxObjMaterialSwitches = 1024;

/// A token as it may appear in a one-line message: printable, at most 24 characters.
std::string printable(std::string_view token) {
  constexpr std::size_t kMaxShown = 24;
  std::string out;
  for (char c : token.substr(0, kMaxShown)) out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  if (token.size() > kMaxShown) out += "...";
  return "'" + out + "'";
}

/// The first `count` bytes of the file (all of it if shorter).
std::string read_prefix(const fs::path& path, std::uintmax_t count) {
  return read_input_prefix(path, "mesh file", count);
}

std::string read_whole_file(const fs::path& path) { return read_prefix(path, std::numeric_limits<std::uintmax_t>::max()); }

std::uint32_t little_endian_u32(std::string_view bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (std::size_t i = 4; i-- > 0;) value = (value << 8) | static_cast<unsigned char>(bytes[at + i]);
  return value;
}

/// The whole token as a number (decimal, exponent, "nan", "inf", an optional sign);
/// nullopt otherwise. Overflow gives infinity, underflow zero.
std::optional<double> parse_number(std::string_view token) {
  std::string_view digits = token;
  if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (end != digits.data() + digits.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    const std::size_t e = digits.find_first_of("eE");
    const bool underflow = e != std::string_view::npos && e + 1 < digits.size() && digits[e + 1] == '-';
    const bool negative = digits.front() == '-';
    if (underflow) return negative ? -0.0 : 0.0;
    return negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  }
  if (ec != std::errc()) return std::nullopt;
  return value;
}

/// Tokens separated by the whitespace assimp's text parsers skip: space, tab, CR.
/// Into `tokens` (cleared first), so a loop over lines reuses one vector's storage.
void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  split_tokens(line, tokens);
  return tokens;
}

std::string_view trim_right(std::string_view line) {
  const std::size_t last = line.find_last_not_of(" \t\r");
  return last == std::string_view::npos ? std::string_view{} : line.substr(0, last + 1);
}

/// Calls visit(line_number, tokens) for every line of `text` (1-based numbers), without
/// the part from `comment` on (when comment != '\0'). With `continuations`, a line ending
/// in a backslash goes on on the next and is visited under its first line's number.
template <class Visit>
void for_each_line(std::string_view text, char comment, bool continuations, Visit&& visit) {
  std::size_t line_number = 0;
  std::size_t first_line = 0;
  bool pending = false;
  std::string joined;
  std::vector<std::string_view> tokens;
  while (!text.empty()) {
    ++line_number;
    const std::size_t eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
    if (comment != '\0') line = line.substr(0, line.find(comment));
    if (continuations) {
      const std::string_view trimmed = trim_right(line);
      if (!trimmed.empty() && trimmed.back() == '\\') {
        if (!pending) first_line = line_number;
        pending = true;
        (joined += trimmed.substr(0, trimmed.size() - 1)) += ' ';
        continue;
      }
      if (pending) {
        joined += line;
        split_tokens(joined, tokens);
        visit(first_line, tokens);
        joined.clear();
        pending = false;
        continue;
      }
    }
    split_tokens(line, tokens);
    visit(line_number, tokens);
  }
  if (pending) {
    split_tokens(joined, tokens);
    visit(first_line, tokens);
  }
}

std::string at_line(std::size_t line_number) { return "line " + std::to_string(line_number) + ": "; }

/// Checks tokens[first..] are numbers (finite unless allow_non_finite).
void require_numbers(const fs::path& path, std::size_t line_number, const std::vector<std::string_view>& tokens,
                     std::size_t first, bool allow_non_finite) {
  for (std::size_t i = first; i < tokens.size(); ++i) {
    const std::optional<double> value = parse_number(tokens[i]);
    if (!value) fail(path, at_line(line_number) + "non-numeric value " + printable(tokens[i]));
    if (!allow_non_finite && !std::isfinite(*value))
      fail(path, at_line(line_number) + "non-finite value " + printable(tokens[i]));
  }
}

/// The whole token as a non-negative integer; nullopt otherwise.
std::optional<std::uint64_t> parse_count(std::string_view token) {
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

/// Tokens of a text separated by space, tab, CR and LF, with the line each is on.
class TokenCursor {
 public:
  explicit TokenCursor(std::string_view text, std::size_t first_line = 1) : text_(text), line_(first_line) {}

  /// The next token, or nullopt at the end of the text.
  std::optional<std::string_view> next() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ == text_.size()) return std::nullopt;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  /// Skips to the end of the current line.
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  /// Line of the last token returned.
  std::size_t line() const { return line_; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_;
};

/// Rejects the characters assimp's line readers take for a line end and cut the line at
/// (CR not followed by LF, form feed, NUL), which would make it read other values than these
/// checks see.
void check_line_ends(const fs::path& path, std::string_view text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (static_cast<unsigned char>(c) > '\r') continue;  // every offending byte is at most CR
    const bool stray_cr = c == '\r' && (i + 1 == text.size() || text[i + 1] != '\n');
    if (stray_cr || c == '\f' || c == '\0') {
      const auto line_number = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + i, '\n'));
      fail(path, at_line(line_number) + (c == '\0' ? "NUL byte" : c == '\f' ? "form feed" : "carriage return") +
                     " inside a line (not a text file?" + std::string(c == '\r' ? " Classic Mac line ends are not read: use LF or CRLF" : "") + ")");
    }
  }
}

/// A number as text, without trailing zeros.
std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

bool has_nul_byte(std::string_view data) { return data.find('\0') != std::string_view::npos; }

bool starts_with_solid(std::string_view data) {
  const std::size_t first = data.find_first_not_of(" \t\r\n");
  return first != std::string_view::npos && data.substr(first, 5) == "solid";
}

/// ASCII STL, as assimp reads it (keywords lowercase, token by token): solid name /
/// facet normal n n n / outer loop / vertex x y z (three) / endloop / endfacet /
/// endsolid name; normals numbers, vertex coordinates finite numbers.
void check_ascii_stl(const fs::path& path, std::string_view text) {
  check_line_ends(path, text);
  enum class State { outside, facet, loop, loop_done };
  State state = State::outside;
  TokenCursor cursor(text);
  std::size_t facets = 0;
  int loop_vertices = 0;
  std::size_t facet_line = 0;
  const auto expect = [&](std::string_view keyword) {
    const std::optional<std::string_view> t = cursor.next();
    if (t != keyword) fail(path, at_line(cursor.line()) + "expected '" + std::string(keyword) + "'");
  };
  const auto numbers = [&](bool allow_non_finite) {
    const std::size_t keyword_line = cursor.line();
    for (int k = 0; k < 3; ++k) {
      const std::optional<std::string_view> t = cursor.next();
      if (!t) fail(path, "truncated at line " + std::to_string(cursor.line()));
      if (cursor.line() != keyword_line) fail(path, at_line(keyword_line) + "expected three numbers on the line");
      require_numbers(path, cursor.line(), {*t}, 0, allow_non_finite);
    }
  };
  const auto require_state = [&](State wanted, std::string_view keyword) {
    if (state != wanted)
      fail(path, at_line(cursor.line()) + "unexpected '" + std::string(keyword) +
                     (state == State::outside ? "' outside a facet" : "' in the facet opened at line " + std::to_string(facet_line)));
  };
  while (const std::optional<std::string_view> token = cursor.next()) {
    const std::string_view keyword = *token;
    if (keyword == "solid" || keyword == "endsolid") {
      require_state(State::outside, keyword);
      cursor.skip_line();
    } else if (keyword == "facet") {
      require_state(State::outside, keyword);
      expect("normal");
      numbers(true);
      state = State::facet;
      facet_line = cursor.line();
    } else if (keyword == "outer") {
      require_state(State::facet, keyword);
      expect("loop");
      state = State::loop;
      loop_vertices = 0;
    } else if (keyword == "vertex") {
      require_state(State::loop, keyword);
      numbers(false);
      ++loop_vertices;
    } else if (keyword == "endloop") {
      require_state(State::loop, keyword);
      if (loop_vertices != 3)
        fail(path, at_line(cursor.line()) + "facet has " + std::to_string(loop_vertices) + " vertices, expected 3");
      state = State::loop_done;
    } else if (keyword == "endfacet") {
      require_state(State::loop_done, keyword);
      state = State::outside;
      ++facets;
    } else {
      fail(path, at_line(cursor.line()) + "unexpected " + printable(keyword) +
                     " in an ASCII STL (keywords: solid facet normal outer loop vertex endloop endfacet endsolid, "
                     "lowercase)");
    }
  }
  if (state != State::outside)
    fail(path, "truncated: the facet opened at line " + std::to_string(facet_line) + " does not end");
  if (facets == 0) fail(path, "contains no triangles");
}

/// Binary STL: 80-byte header, uint32 count, 50 bytes per triangle; or ASCII STL.
void check_stl(const fs::path& path, std::uintmax_t size) {
  constexpr std::size_t kHeader = 84;
  constexpr std::uint64_t kPerTriangle = 50;
  if (size >= kHeader) {
    const std::string head = read_prefix(path, kHeader);
    if (head.size() < kHeader) fail(path, "changed while being read");
    const std::uint32_t count = little_endian_u32(head, 80);
    const std::uint64_t expected = kHeader + std::uint64_t{count} * kPerTriangle;
    if (expected == size) {
      if (count == 0) fail(path, "binary STL contains no triangles");
      return;
    }
    const std::string data = read_whole_file(path);
    if (!starts_with_solid(data) || has_nul_byte(data))
      fail(path, "not a valid STL: as binary STL its header announces " + std::to_string(count) + " triangles, " +
                     std::to_string(expected) + " bytes, but the file has " + std::to_string(size) +
                     " bytes (truncated or not an STL), and it is not ASCII STL");
    check_ascii_stl(path, data);
    return;
  }
  const std::string data = read_whole_file(path);
  if (!starts_with_solid(data) || has_nul_byte(data))
    fail(path, "not a valid STL: " + std::to_string(size) +
                   " bytes, shorter than a binary STL header (84 bytes), and not ASCII STL");
  check_ascii_stl(path, data);
}

/// OBJ: 'v' lines x y z and optional w or colour, all finite numbers; 'f' lines with at
/// least three corners, and at least one of them.
void check_obj(const fs::path& path, std::string_view text) {
  check_line_ends(path, text);
  std::size_t faces = 0;
  std::size_t material_switches = 0;
  for_each_line(text, '#', true, [&](std::size_t n, const std::vector<std::string_view>& tokens) {
    if (tokens.empty()) return;
    if (tokens[0] == "v") {
      if (tokens.size() < 4) fail(path, at_line(n) + "expected 'v x y z'");
      require_numbers(path, n, tokens, 1, false);
    } else if (tokens[0] == "f") {
      if (tokens.size() < 4) fail(path, at_line(n) + "a face needs at least 3 vertices");
      ++faces;
    } else if (tokens[0] == "usemtl" && ++material_switches > kMaxObjMaterialSwitches) {
      fail(path, at_line(n) + "more than " + std::to_string(kMaxObjMaterialSwitches) +
                     " 'usemtl' material switches (the reader's bound; a capsule needs one per part)");
    }
  });
  if (faces == 0) fail(path, "contains no triangles (no 'f' lines)");
}

/// OFF: the keyword ([C][N]OFF), the counts #V #F [#E], #V lines 'x y z [colour]', #F
/// lines 'k i_1 .. i_k [colour]' with k >= 3 and 0 <= i < #V; finite numbers only.
void check_off(const fs::path& path, std::string_view text) {
  check_line_ends(path, text);
  enum class Stage { keyword, counts, vertices, faces, done };
  Stage stage = Stage::keyword;
  std::uint64_t num_vertices = 0;
  std::uint64_t num_faces = 0;
  std::uint64_t seen = 0;
  const auto count_at = [&](std::size_t n, std::string_view token, const char* what) {
    const std::optional<std::uint64_t> value = parse_count(token);
    if (!value) fail(path, at_line(n) + "expected " + what + ", found " + printable(token));
    return *value;
  };
  for_each_line(text, '#', false, [&](std::size_t n, const std::vector<std::string_view>& tokens) {
    if (tokens.empty()) return;
    std::size_t first = 0;
    if (stage == Stage::keyword) {
      const std::string_view keyword = tokens[0];
      if (keyword != "OFF" && keyword != "COFF" && keyword != "NOFF" && keyword != "CNOFF")
        fail(path, at_line(n) + "expected the 'OFF' keyword, found " + printable(keyword));
      if (tokens.size() > 1 && lower(tokens[1]) == "binary") fail(path, "binary OFF is not supported");
      stage = Stage::counts;
      first = 1;
      if (tokens.size() == 1) return;
    }
    require_numbers(path, n, tokens, first, false);
    switch (stage) {
      case Stage::keyword: break;
      case Stage::counts:
        if (tokens.size() < first + 2) fail(path, at_line(n) + "expected the counts '#vertices #faces #edges'");
        num_vertices = count_at(n, tokens[first], "the vertex count");
        num_faces = count_at(n, tokens[first + 1], "the face count");
        if (num_faces == 0) fail(path, "contains no triangles (no faces)");
        stage = num_vertices > 0 ? Stage::vertices : Stage::faces;
        break;
      case Stage::vertices:
        if (tokens.size() < 3) fail(path, at_line(n) + "expected 'x y z'");
        if (++seen == num_vertices) stage = Stage::faces, seen = 0;
        break;
      case Stage::faces: {
        const std::uint64_t k = count_at(n, tokens[0], "the face's vertex count");
        if (k < 3) fail(path, at_line(n) + "face has " + std::to_string(k) + " vertices, at least 3 needed");
        if (tokens.size() < k + 1) fail(path, at_line(n) + "face announces " + std::to_string(k) + " vertices, lists fewer");
        for (std::size_t i = 1; i <= k; ++i)
          if (count_at(n, tokens[i], "a vertex index") >= num_vertices)
            fail(path, at_line(n) + "vertex index " + std::string(tokens[i]) + " out of range (" +
                           std::to_string(num_vertices) + " vertices)");
        if (++seen == num_faces) stage = Stage::done;
        break;
      }
      case Stage::done: break;
    }
  });
  if (stage != Stage::done)
    fail(path, "truncated: the header announces " + std::to_string(num_vertices) + " vertices and " +
                   std::to_string(num_faces) + " faces");
}

/// PLY scalar types by name: size in bytes, floating point or signed integer.
struct PlyType {
  int size = 0;
  bool floating = false;
  bool is_signed = false;
};

std::optional<PlyType> ply_type(std::string_view name) {
  if (name == "char" || name == "int8") return PlyType{1, false, true};
  if (name == "uchar" || name == "uint8") return PlyType{1, false, false};
  if (name == "short" || name == "int16") return PlyType{2, false, true};
  if (name == "ushort" || name == "uint16") return PlyType{2, false, false};
  if (name == "int" || name == "int32") return PlyType{4, false, true};
  if (name == "uint" || name == "uint32") return PlyType{4, false, false};
  if (name == "float" || name == "float32") return PlyType{4, true, true};
  if (name == "double" || name == "float64") return PlyType{8, true, true};
  return std::nullopt;
}

struct PlyProperty {
  std::string name;
  PlyType type;                      ///< of the value, or of the list items
  std::optional<PlyType> list_count; ///< set for a list property
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyEncoding { ascii, binary_little_endian, binary_big_endian };

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;
  std::size_t body_line = 0;
};

PlyHeader parse_ply_header(const fs::path& path, std::string_view data) {
  PlyHeader header;
  bool format_seen = false;
  std::size_t line_number = 0;
  std::size_t pos = 0;
  if (data.substr(0, 3) != "ply" || data.size() < 4 || (data[3] != '\n' && data[3] != '\r'))
    fail(path, "not a PLY file (no 'ply' magic)");
  while (true) {
    ++line_number;
    const std::size_t eol = data.find('\n', pos);
    if (eol == std::string_view::npos) fail(path, "truncated PLY header (no 'end_header')");
    const std::vector<std::string_view> tokens = split_tokens(data.substr(pos, eol - pos));
    pos = eol + 1;
    if (line_number == 1) {
      if (tokens.size() != 1 || tokens[0] != "ply") fail(path, "not a PLY file (no 'ply' magic)");
      continue;
    }
    if (tokens.empty() || tokens[0] == "comment" || tokens[0] == "obj_info") continue;
    if (tokens[0] == "end_header") break;
    if (tokens[0] == "format") {
      if (tokens.size() != 3) fail(path, at_line(line_number) + "expected 'format <encoding> 1.0'");
      if (tokens[1] == "ascii") header.encoding = PlyEncoding::ascii;
      else if (tokens[1] == "binary_little_endian") header.encoding = PlyEncoding::binary_little_endian;
      else if (tokens[1] == "binary_big_endian") header.encoding = PlyEncoding::binary_big_endian;
      else fail(path, at_line(line_number) + "unknown PLY format " + printable(tokens[1]));
      format_seen = true;
    } else if (tokens[0] == "element") {
      const std::optional<std::uint64_t> count = tokens.size() == 3 ? parse_count(tokens[2]) : std::nullopt;
      if (!count) fail(path, at_line(line_number) + "expected 'element <name> <count>'");
      header.elements.push_back({std::string(tokens[1]), *count, {}});
    } else if (tokens[0] == "property") {
      if (header.elements.empty()) fail(path, at_line(line_number) + "'property' before any 'element'");
      PlyProperty property;
      if (tokens.size() == 5 && tokens[1] == "list") {
        property.list_count = ply_type(tokens[2]);
        const std::optional<PlyType> item = ply_type(tokens[3]);
        if (!property.list_count || property.list_count->floating || !item)
          fail(path, at_line(line_number) + "bad list property types");
        property.type = *item;
        property.name = tokens[4];
      } else if (tokens.size() == 3 && ply_type(tokens[1])) {
        property.type = *ply_type(tokens[1]);
        property.name = tokens[2];
      } else {
        fail(path, at_line(line_number) + "expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
      header.elements.back().properties.push_back(property);
    } else {
      fail(path, at_line(line_number) + "unexpected " + printable(tokens[0]) + " in the PLY header");
    }
  }
  if (!format_seen) fail(path, "PLY header has no 'format' line");
  header.body_offset = pos;
  header.body_line = line_number + 1;
  return header;
}

/// Values of a PLY body in order. ASCII as assimp reads it: one element instance per
/// non-blank line, holding exactly the instance's values.
class PlyReader {
 public:
  PlyReader(const fs::path& path, std::string_view data, const PlyHeader& header)
      : path_(path), data_(data), encoding_(header.encoding), pos_(header.body_offset),
        rest_(data.substr(header.body_offset)), line_(header.body_line - 1) {}

  void begin_instance() {
    if (encoding_ != PlyEncoding::ascii) return;
    do {
      if (rest_.empty()) fail(path_, "truncated: the PLY data ends before the header's element counts are met");
      ++line_;
      const std::size_t eol = rest_.find('\n');
      split_tokens(rest_.substr(0, eol), tokens_);
      rest_ = eol == std::string_view::npos ? std::string_view{} : rest_.substr(eol + 1);
    } while (tokens_.empty());
    next_token_ = 0;
  }

  void end_instance() const {
    if (encoding_ == PlyEncoding::ascii && next_token_ != tokens_.size())
      fail(path_, at_line(line_) + "more values than the header's properties for this element");
  }

  double next(const PlyType& type) {
    if (encoding_ == PlyEncoding::ascii) {
      if (next_token_ == tokens_.size())
        fail(path_, at_line(line_) + "fewer values than the header's properties for this element");
      const std::string_view token = tokens_[next_token_++];
      const std::optional<double> value = parse_number(token);
      if (!value) fail(path_, at_line(line_) + "non-numeric value " + printable(token));
      if (!std::isfinite(*value)) fail(path_, at_line(line_) + "non-finite value " + printable(token));
      return *value;
    }
    const auto size = static_cast<std::size_t>(type.size);
    if (data_.size() - pos_ < size)
      fail(path_, "truncated: the PLY data ends before the header's element counts are met");
    std::array<unsigned char, 8> bytes{};
    std::memcpy(bytes.data(), data_.data() + pos_, size);
    pos_ += size;
    if ((encoding_ == PlyEncoding::binary_big_endian) == (std::endian::native == std::endian::little))
      std::reverse(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(size));
    return decode(bytes, type);
  }
  std::string where() const {
    return encoding_ == PlyEncoding::ascii ? at_line(line_) : "byte " + std::to_string(pos_) + ": ";
  }

 private:
  static double decode(const std::array<unsigned char, 8>& bytes, const PlyType& type) {
    if (type.floating && type.size == 4) return std::bit_cast<float>(std::array<unsigned char, 4>{bytes[0], bytes[1], bytes[2], bytes[3]});
    if (type.floating) return std::bit_cast<double>(bytes);
    std::uint64_t value = 0;
    for (int i = type.size; i-- > 0;) value = (value << 8) | bytes[static_cast<std::size_t>(i)];
    const int unused_bits = 64 - 8 * type.size;
    if (type.is_signed && unused_bits > 0)
      return static_cast<double>(static_cast<std::int64_t>(value << unused_bits) >> unused_bits);
    return static_cast<double>(value);
  }

  const fs::path& path_;
  std::string_view data_;
  PlyEncoding encoding_;
  std::size_t pos_;
  std::string_view rest_;
  std::size_t line_;
  std::vector<std::string_view> tokens_;
  std::size_t next_token_ = 0;
};

/// PLY: a well-formed header; a body holding every element the header announces; finite
/// vertex coordinates; faces (vertex_indices or vertex_index) of at least 3 vertices,
/// indices in range. Integers are read unsigned: a negative index is out of range.
void check_ply(const fs::path& path, std::string_view data) {
  constexpr double kMaxListLength = 1 << 16;
  const PlyHeader header = parse_ply_header(path, data);
  check_line_ends(path, header.encoding == PlyEncoding::ascii ? data : data.substr(0, header.body_offset));
  std::uint64_t num_vertices = 0;
  bool has_faces = false;
  for (const PlyElement& e : header.elements) {
    if (e.name == "vertex") num_vertices = e.count;
    if (e.name == "face" && e.count > 0) has_faces = true;
  }
  if (!has_faces) fail(path, "contains no triangles (no faces)");
  for (const PlyElement& e : header.elements) {
    const auto has = [&](std::string_view name, bool list) {
      return std::any_of(e.properties.begin(), e.properties.end(),
                         [&](const PlyProperty& p) { return p.name == name && p.list_count.has_value() == list; });
    };
    // An instance of an element without properties takes no bytes, so nothing bounds its
    // count by the file's size; such an element carries nothing and is refused.
    if (e.properties.empty() && e.count > 0) fail(path, "the PLY element '" + e.name + "' has no properties");
    if (e.name == "vertex" && !(has("x", false) && has("y", false) && has("z", false)))
      fail(path, "the PLY vertex element lacks one of the properties x, y, z");
    if (e.name == "face" && !has("vertex_indices", true) && !has("vertex_index", true))
      fail(path, "the PLY face element has no list property 'vertex_indices'");
  }
  PlyReader reader(path, data, header);
  for (const PlyElement& element : header.elements) {
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    for (std::uint64_t i = 0; i < element.count; ++i) {
      reader.begin_instance();
      for (const PlyProperty& property : element.properties) {
        if (!property.list_count) {
          const double value = reader.next(property.type);
          if (is_vertex && !std::isfinite(value) && (property.name == "x" || property.name == "y" || property.name == "z"))
            fail(path, "vertex " + std::to_string(i) + " has a non-finite coordinate");
          continue;
        }
        const double count = reader.next(*property.list_count);
        if (count < 0.0 || count != std::floor(count) || count > kMaxListLength)
          fail(path, reader.where() + "bad list length " + number_text(count) + " in element '" + element.name + "'");
        const bool indices = is_face && (property.name == "vertex_indices" || property.name == "vertex_index");
        if (indices && count < 3)
          fail(path, reader.where() + "face " + std::to_string(i) + " has " + std::to_string(static_cast<long>(count)) +
                         " vertices, at least 3 needed");
        for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(count); ++k) {
          const double value = reader.next(property.type);
          if (indices && (value < 0.0 || value >= static_cast<double>(num_vertices) || value != std::floor(value)))
            fail(path, reader.where() + "face " + std::to_string(i) + " refers to vertex " + number_text(value) +
                           " of " + std::to_string(num_vertices));
        }
      }
      reader.end_instance();
    }
  }
}

/// The deepest nesting of objects and arrays in JSON text (strings skipped), counted up to
/// the first level beyond `bound`.
int json_nesting_depth(std::string_view text, int bound) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > bound) return depth;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return 0;
}

/// glTF's JSON: nested at most kMaxJsonDepth levels, its node hierarchy at most kMaxNodeDepth
/// deep, both before assimp (which recurses on each) reads it; valid JSON; no line-loop or
/// line-strip primitive. Cycles and indices out of range are left to assimp's own checks,
/// which refuse them.
void check_gltf_json(const fs::path& path, std::string_view text) {
  if (json_nesting_depth(text, kMaxJsonDepth) > kMaxJsonDepth)
    fail(path, "its JSON is nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  // glTF is UTF-8 JSON (glTF 2.0, sec. 3.2); assimp's reader takes some text that is not,
  // and the checks below must see what it sees.
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    std::string why = e.what();
    for (char& c : why)
      if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
    fail(path, "cannot be read: its JSON is not valid (glTF needs UTF-8 JSON): " + why);
  }
  if (!j.is_object()) fail(path, "its JSON is not an object");
  // Line loops and line strips (modes 2, 3) carry no triangles, and assimp 5.2 dereferences a
  // null pointer on some of them (found by tests/fuzz): refused before it reads them.
  if (const auto meshes = j.find("meshes"); meshes != j.end() && meshes->is_array())
    for (std::size_t m = 0; m < meshes->size(); ++m) {
      const nlohmann::json& mesh = (*meshes)[m];
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
      for (const nlohmann::json& prim : mesh["primitives"]) {
        if (!prim.is_object() || !prim.contains("mode") || !prim["mode"].is_number_integer()) continue;
        const auto mode = prim["mode"].get<long long>();
        if (mode == 2 || mode == 3)
          fail(path, "mesh " + std::to_string(m) + " has a line " + (mode == 2 ? "loop" : "strip") +
                         " primitive (glTF mode " + std::to_string(mode) + "), which is not read (capsule reads triangles)");
      }
    }
  const auto nodes = j.find("nodes");
  if (nodes == j.end() || !nodes->is_array()) return;
  const std::size_t n = nodes->size();
  std::vector<std::vector<std::size_t>> children(n);
  std::vector<bool> is_child(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const nlohmann::json& node = (*nodes)[i];
    if (!node.is_object() || !node.contains("children")) continue;
    const nlohmann::json& c = node["children"];  // present: the const operator[] finds it
    if (!c.is_array()) continue;
    for (const nlohmann::json& k : c)
      if (k.is_number_unsigned() && k.get<std::uint64_t>() < n) {
        children[i].push_back(k.get<std::size_t>());
        is_child[k.get<std::size_t>()] = true;
      }
  }
  // Depth-first from every root, iteratively; a tree visits each node once, so more visits
  // than nodes means shared children or a cycle, which assimp refuses: stop there.
  std::size_t visits = 0;
  std::vector<std::pair<std::size_t, int>> stack;
  for (std::size_t root = 0; root < n; ++root) {
    if (is_child[root]) continue;
    stack.push_back({root, 0});
    while (!stack.empty()) {
      const auto [i, depth] = stack.back();
      stack.pop_back();
      if (depth > kMaxNodeDepth) fail(path, "node hierarchy deeper than " + std::to_string(kMaxNodeDepth));
      if (++visits > n) return;
      for (std::size_t k : children[i]) stack.push_back({k, depth + 1});
    }
  }
}

/// GLB: 12-byte header 'glTF', version, total length equal to the file size; a JSON chunk
/// and an optional BIN chunk whose lengths fit in the file (read before anything is
/// allocated for them); the JSON as check_gltf_json.
void check_glb(const fs::path& path, std::uintmax_t size) {
  constexpr std::size_t kHeader = 12;
  constexpr std::size_t kChunkHeader = 8;
  const std::string head = read_prefix(path, kHeader + kChunkHeader);
  if (head.size() < kHeader || head.substr(0, 4) != "glTF") fail(path, "not a GLB file (no 'glTF' magic)");
  const std::uint32_t length = little_endian_u32(head, 8);
  if (length != size)
    fail(path, "truncated or damaged GLB: its header says " + std::to_string(length) + " bytes, the file has " +
                   std::to_string(size));
  if (head.size() < kHeader + kChunkHeader) fail(path, "truncated GLB: no JSON chunk");
  const std::uint64_t json_length = little_endian_u32(head, kHeader);
  if (head.substr(kHeader + 4, 4) != "JSON") fail(path, "damaged GLB: the first chunk is not JSON");
  const std::uint64_t after_json = kHeader + kChunkHeader + json_length;
  if (after_json > size)
    fail(path, "damaged GLB: its JSON chunk says " + std::to_string(json_length) + " bytes, the file has " +
                   std::to_string(size - kHeader - kChunkHeader) + " after the headers");
  const std::string data = read_prefix(path, size);
  if (after_json + kChunkHeader <= size) {
    const std::uint64_t bin_length = little_endian_u32(data, static_cast<std::size_t>(after_json));
    if (after_json + kChunkHeader + bin_length > size)
      fail(path, "damaged GLB: its second chunk says " + std::to_string(bin_length) + " bytes, the file has " +
                     std::to_string(size - after_json - kChunkHeader) + " after its header");
  }
  check_gltf_json(path, std::string_view(data).substr(kHeader + kChunkHeader, static_cast<std::size_t>(json_length)));
}

/// Checks the file before assimp reads it: assimp takes some malformed numbers for zeros
/// or parts of numbers (fast_atof), clamps out-of-range OFF indices, and aborts on some
/// malformed PLY (an ai_assert in its triangulation), and recurses on glTF's nesting.
void check_content(const fs::path& path, Format format) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail(path, "cannot be read: " + ec.message());
  if (size == 0) fail(path, "is empty");
  switch (format) {
    case Format::stl: check_stl(path, size); break;
    case Format::glb: check_glb(path, size); break;
    case Format::obj: check_obj(path, read_whole_file(path)); break;
    case Format::off: check_off(path, read_whole_file(path)); break;
    case Format::ply: check_ply(path, read_whole_file(path)); break;
    case Format::gltf: check_gltf_json(path, read_whole_file(path)); break;
  }
}

struct PositionKey {
  std::array<std::uint64_t, 3> bits;
  bool operator==(const PositionKey&) const = default;
};

/// Bit pattern of a position; +0 and -0 are the same position.
PositionKey key_of(const Eigen::Vector3d& p) {
  return {{std::bit_cast<std::uint64_t>(p.x() + 0.0), std::bit_cast<std::uint64_t>(p.y() + 0.0),
           std::bit_cast<std::uint64_t>(p.z() + 0.0)}};
}

std::uint64_t hash_of(const PositionKey& k) {
  std::uint64_t h = k.bits[0] * 0x9e3779b97f4a7c15ULL ^ k.bits[1] * 0xc2b2ae3d27d4eb4fULL ^ k.bits[2] * 0x165667b19e3779f9ULL;
  h ^= h >> 32;
  h *= 0xff51afd7ed558ccdULL;
  return h ^ (h >> 29);
}

/// Distinct positions, each stored once in `positions`, found by open addressing.
class PositionIndex {
 public:
  /// Index of `p` in `positions`, appending it if no bit-identical position is there.
  /// Room for `slots` table entries (rounded up to a power of two) before the first growth.
  void reserve(std::size_t slots) {
    std::size_t size = 64;
    while (size < slots) size *= 2;
    if (size > slots_.size()) slots_.assign(size, kEmpty);
  }

  std::uint32_t find_or_add(const Eigen::Vector3d& p, std::vector<Eigen::Vector3d>& positions) {
    if (2 * (positions.size() + 1) > slots_.size()) rehash(positions, std::max<std::size_t>(64, 2 * slots_.size()));
    const PositionKey key = key_of(p);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash_of(key) & mask;; i = (i + 1) & mask) {
      const std::uint32_t slot = slots_[i];
      if (slot == kEmpty) {
        slots_[i] = static_cast<std::uint32_t>(positions.size());
        positions.push_back(p);
        return slots_[i];
      }
      if (key_of(positions[slot]) == key) return slot;
    }
  }

 private:
  static constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();

  void rehash(const std::vector<Eigen::Vector3d>& positions, std::size_t size) {
    slots_.assign(size, kEmpty);
    const std::size_t mask = size - 1;
    for (std::size_t v = 0; v < positions.size(); ++v) {
      std::size_t i = hash_of(key_of(positions[v])) & mask;
      while (slots_[i] != kEmpty) i = (i + 1) & mask;
      slots_[i] = static_cast<std::uint32_t>(v);
    }
  }

  std::vector<std::uint32_t> slots_;
};

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return out;
}

/// Welded triangles collected from the scene in node order, positions in file units.
class SceneCollector {
 public:
  SceneCollector(const aiScene& scene, const fs::path& path, bool parts_in_format)
      : scene_(scene), path_(path), parts_in_format_(parts_in_format) {}

  void collect() {
    // Sizes up front, so the arrays and the weld's table grow once: a triangle soup (STL) shares
    // each position among ~6 records, so a table of twice records/6 slots rarely grows.
    std::size_t records = 0, faces = 0;
    for (unsigned i = 0; i < scene_.mNumMeshes; ++i)
      if (scene_.mMeshes[i] != nullptr) {
        records += scene_.mMeshes[i]->mNumVertices;
        faces += scene_.mMeshes[i]->mNumFaces;
      }
    mesh.triangles.reserve(faces);
    mesh.parts.reserve(faces);
    mesh.vertices_B.reserve(records / 6 + 16);
    index_.reserve(records / 3 + 64);
    visit(*scene_.mRootNode, Eigen::Matrix4d::Identity(), true, 0);
  }

  Mesh mesh;
  bool all_tagged = true;
  std::size_t vertex_records = 0;
  std::size_t dropped_primitives = 0;

 private:
  void visit(const aiNode& node, const Eigen::Matrix4d& parent_from_node, bool identity, int depth) {
    if (depth > kMaxNodeDepth) fail(path_, "node hierarchy deeper than " + std::to_string(kMaxNodeDepth));
    const bool node_identity = node.mTransformation.IsIdentity();
    const Eigen::Matrix4d file_from_node = node_identity ? parent_from_node : parent_from_node * to_eigen(node.mTransformation);
    const bool is_identity = identity && node_identity;
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
      if (node.mMeshes[i] >= scene_.mNumMeshes || scene_.mMeshes[node.mMeshes[i]] == nullptr)
        fail(path_, "a node refers to a missing mesh");
      add_mesh(*scene_.mMeshes[node.mMeshes[i]], node, file_from_node, is_identity);
    }
    for (unsigned i = 0; i < node.mNumChildren; ++i)
      if (node.mChildren[i] != nullptr) visit(*node.mChildren[i], file_from_node, is_identity, depth + 1);
  }

  std::optional<Part> part_of(const aiMesh& m, const aiNode& node) const {
    if (!parts_in_format_) return std::nullopt;
    if (auto p = part_from_string(m.mName.C_Str())) return p;
    return part_from_string(node.mName.C_Str());
  }

  void add_mesh(const aiMesh& m, const aiNode& node, const Eigen::Matrix4d& file_from_node, bool identity) {
    const std::optional<Part> part = part_of(m, node);
    const bool mirrored = !identity && file_from_node.topLeftCorner<3, 3>().determinant() < 0.0;
    constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> welded(m.mNumVertices, kUnset);
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices > 0 && face.mIndices == nullptr) fail(path_, "a face has no vertex indices");
      if (face.mNumIndices != 3) {
        ++dropped_primitives;
        continue;
      }
      Triangle t{};
      for (int k = 0; k < 3; ++k) {
        const unsigned v = face.mIndices[k];
        if (v >= m.mNumVertices) fail(path_, "triangle refers to vertex " + std::to_string(v) + " of " + std::to_string(m.mNumVertices));
        if (welded[v] == kUnset) welded[v] = weld(m.mVertices[v], file_from_node, identity);
        t[k] = welded[v];
      }
      if (mirrored) std::swap(t[1], t[2]);
      mesh.triangles.push_back(t);
      mesh.parts.push_back(part.value_or(Part::other));
      if (!part) all_tagged = false;
    }
  }

  std::uint32_t weld(const aiVector3D& v, const Eigen::Matrix4d& file_from_node, bool identity) {
    ++vertex_records;
    Eigen::Vector3d p(v.x, v.y, v.z);
    if (!identity) p = (file_from_node * p.homogeneous()).hnormalized();
    if (!p.allFinite()) {
      std::ostringstream what;
      const bool file_finite = std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
      if (file_finite)  // the node transform made it so: a singular matrix (w = 0) or an overflow
        what << "the node transforms take vertex (" << v.x << ", " << v.y << ", " << v.z
             << ") to a non-finite point (a singular or degenerate node matrix?) in triangle " << mesh.triangles.size();
      else
        what << "non-finite coordinate (" << v.x << ", " << v.y << ", " << v.z << ") in triangle " << mesh.triangles.size();
      fail(path_, what.str());
    }
    if (mesh.vertices_B.size() >= std::numeric_limits<std::uint32_t>::max()) fail(path_, "more than 2^32 - 1 vertices");
    return index_.find_or_add(p, mesh.vertices_B);
  }

  const aiScene& scene_;
  const fs::path& path_;
  bool parts_in_format_;
  PositionIndex index_;
};

/// Whether `path` is `folder` or lies below it (both absolute, lexically normal).
bool lies_within(const fs::path& path, const fs::path& folder) {
  auto p = path.begin();
  for (auto f = folder.begin(); f != folder.end(); ++f, ++p) {
    if (f->empty()) continue;  // a trailing separator
    if (p == path.end() || *p != *f) return false;
  }
  return true;
}

/// assimp's file access for one model. Every file it opens (the model, a glTF buffer or
/// image, an OBJ material library) must resolve, symbolic links followed, to a regular file
/// in the model's folder or below it. Anything else is refused without being opened (a FIFO
/// would block in open(), a device stream for ever, a path with ../ or a link lead out of
/// the folder), and the first refusal becomes the read's error, even where assimp would
/// carry on without the file. A file that does not exist is no refusal: assimp decides
/// (an OBJ without its .mtl reads with the default material).
class ConfinedIOSystem final : public Assimp::DefaultIOSystem {
 public:
  explicit ConfinedIOSystem(const fs::path& model)
      : model_(fs::absolute(model).lexically_normal()), folder_(fs::weakly_canonical(model_.parent_path())) {}

  bool Exists(const char* file) const override { return allowed(file) && Assimp::DefaultIOSystem::Exists(file); }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (!allowed(file)) return nullptr;
    return Assimp::DefaultIOSystem::Open(file, mode);
  }

  /// Why a file was refused ("" if none was).
  const std::string& refusal() const { return refusal_; }

 private:
  bool allowed(const char* file) const {
    std::error_code ec;
    const fs::path asked = fs::absolute(fs::path(file), ec).lexically_normal();
    if (ec) return refuse(file, "cannot be resolved");
    if (asked == model_) return true;  // named by the user, checked by check_file
    const fs::path real = fs::weakly_canonical(asked, ec);
    if (ec) return refuse(file, "cannot be resolved");
    if (!lies_within(real, folder_)) return refuse(file, "outside the model's folder");
    const fs::file_status status = fs::status(real, ec);
    if (!fs::exists(status)) return false;
    if (!fs::is_regular_file(status)) return refuse(file, "not a regular file");
    return true;
  }
  bool refuse(const char* file, const char* why) const {
    if (!refusal_.empty()) return false;
    // The name as assimp built it (the model's folder and the reference), printable, its end kept.
    constexpr std::size_t kMaxShown = 96;
    std::string name;
    for (const char* c = file; *c != '\0'; ++c) name += std::isprint(static_cast<unsigned char>(*c)) ? *c : '?';
    if (name.size() > kMaxShown) name = "..." + name.substr(name.size() - kMaxShown);
    refusal_ = "refers to '" + name + "', " + why + " (not read)";
    return false;
  }

  fs::path model_;
  fs::path folder_;
  mutable std::string refusal_;
};

void check_file(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) fail(path, "cannot be accessed: " + ec.message());
  if (!fs::exists(status)) fail(path, "does not exist");
  if (fs::is_directory(status)) fail(path, "is a directory, not a file");
  if (!fs::is_regular_file(status)) fail(path, "is not a regular file");
}

/// Triangles of `mesh` grouped into named pieces: one per part present, or one in all.
struct Piece {
  std::string name;
  std::vector<std::size_t> triangles;
};

std::vector<Piece> pieces_of(const Mesh& mesh, bool per_part) {
  if (!per_part) {
    Piece all{"capsule", {}};
    all.triangles.resize(mesh.num_triangles());
    for (std::size_t f = 0; f < all.triangles.size(); ++f) all.triangles[f] = f;
    return {all};
  }
  std::vector<Piece> pieces;
  for (Part p : kAllParts) {
    Piece piece{std::string(to_string(p)), {}};
    for (std::size_t f = 0; f < mesh.num_triangles(); ++f)
      if (mesh.parts[f] == p) piece.triangles.push_back(f);
    if (!piece.triangles.empty()) pieces.push_back(std::move(piece));
  }
  return pieces;
}

aiMesh* make_ai_mesh(const Mesh& mesh, const Piece& piece) {
  auto out = std::make_unique<aiMesh>();
  out->mName = aiString(piece.name);
  out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out->mMaterialIndex = 0;
  constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> local(mesh.num_vertices(), kUnset);
  std::vector<std::uint32_t> order;
  for (std::size_t f : piece.triangles)
    for (std::uint32_t v : mesh.triangles[f])
      if (local[v] == kUnset) {
        local[v] = static_cast<std::uint32_t>(order.size());
        order.push_back(v);
      }
  out->mNumVertices = static_cast<unsigned>(order.size());
  out->mVertices = new aiVector3D[order.size()];
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Eigen::Vector3d& p = mesh.vertices_B[order[i]];
    out->mVertices[i] = aiVector3D(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  out->mNumFaces = static_cast<unsigned>(piece.triangles.size());
  out->mFaces = new aiFace[piece.triangles.size()];
  for (std::size_t i = 0; i < piece.triangles.size(); ++i) {
    aiFace& face = out->mFaces[i];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) face.mIndices[k] = local[mesh.triangles[piece.triangles[i]][k]];
  }
  return out.release();
}

/// A scene of one node per piece under the root, identity transforms, one material.
std::unique_ptr<aiScene> make_scene(const Mesh& mesh, bool per_part) {
  const std::vector<Piece> pieces = pieces_of(mesh, per_part);
  auto scene = std::make_unique<aiScene>();
  scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene->mNumMaterials = 1;
  scene->mMeshes = new aiMesh*[pieces.size()]{};
  scene->mRootNode = new aiNode("root");
  scene->mRootNode->mChildren = new aiNode*[pieces.size()]{};
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    scene->mMeshes[i] = make_ai_mesh(mesh, pieces[i]);
    ++scene->mNumMeshes;
    auto* node = new aiNode(pieces[i].name);
    node->mParent = scene->mRootNode;
    node->mMeshes = new unsigned[1]{static_cast<unsigned>(i)};
    node->mNumMeshes = 1;
    scene->mRootNode->mChildren[i] = node;
    ++scene->mRootNode->mNumChildren;
  }
  return scene;
}


void write_checked(const Mesh& mesh, const fs::path& path, const FormatInfo& format) {
  if (const std::string why = validate_arrays(mesh); !why.empty()) fail(path, "cannot write an invalid mesh: " + why);
  if (mesh.empty()) fail(path, "cannot write a mesh without triangles");
  constexpr double kFloatMax = std::numeric_limits<float>::max();
  for (const Eigen::Vector3d& v : mesh.vertices_B)
    if (v.cwiseAbs().maxCoeff() > kFloatMax) fail(path, "a coordinate exceeds the float32 range of the file");
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) fail(path, "folder '" + folder.string() + "' does not exist");
  if (fs::is_directory(path, ec)) fail(path, "is a directory");

  const std::unique_ptr<aiScene> scene = make_scene(mesh, format.carries_parts);
  // To memory, then through the one atomic writer: assimp's own file output reports no
  // write error (a full disk left a truncated file and success).
  std::string bytes;
  std::string error;
  try {
    Assimp::Exporter exporter;
    const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), format.assimp_export_id);
    if (blob == nullptr) error = std::string("cannot be written: ") + exporter.GetErrorString();
    else if (blob->next != nullptr) error = "cannot be written: the exporter made more than one file";
    else bytes.assign(static_cast<const char*>(blob->data), blob->size);
  } catch (const std::exception& e) {
    error = std::string("cannot be written: ") + e.what();
  }
  if (!error.empty()) fail(path, error);
  try {
    write_file_atomically(path, bytes);
  } catch (const InputError& e) {
    std::string why = e.what();
    if (const std::string prefix = path.string() + ": "; why.rfind(prefix, 0) == 0) why.erase(0, prefix.size());
    fail(path, why);
  }
}

}  // namespace

bool is_readable_extension(const fs::path& path) { return format_of(path) != nullptr; }

bool is_writable_extension(const fs::path& path) {
  const FormatInfo* f = format_of(path);
  return f != nullptr && f->writable;
}

Mesh read_mesh(const fs::path& path, const ReadOptions& options, ReadReport* report) {
  const FormatInfo* format = format_of(path);
  if (format == nullptr)
    fail(path, "unsupported extension '" + path.extension().string() + "' (readable: " + extension_list(false) + ")");
  check_file(path);
  check_content(path, format->format);

  Assimp::Importer importer;
  auto* io = new ConfinedIOSystem(path);
  importer.SetIOHandler(io);  // the importer owns it
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_ValidateDataStructure);
  } catch (const std::exception& e) {
    if (!io->refusal().empty()) fail(path, io->refusal());
    fail(path, std::string("cannot be read: ") + e.what());
  }
  if (!io->refusal().empty()) fail(path, io->refusal());
  if (scene == nullptr) fail(path, std::string("cannot be read: ") + importer.GetErrorString());
  if (scene->mRootNode == nullptr) fail(path, "contains no node hierarchy");

  SceneCollector collector(*scene, path, format->carries_parts);
  collector.collect();
  Mesh mesh = std::move(collector.mesh);
  if (mesh.empty()) fail(path, "contains no triangles");

  const double scale = metres_per(options.units);
  if (scale != 1.0)
    for (Eigen::Vector3d& v : mesh.vertices_B) v *= scale;
  const bool parts_from_file = collector.all_tagged && format->carries_parts && !options.retag_parts;
  if (!parts_from_file) tag_parts_by_geometry(mesh);
  if (report != nullptr) {
    report->parts_from_file = parts_from_file;
    report->welded_vertices = collector.vertex_records - mesh.num_vertices();
    report->dropped_primitives = collector.dropped_primitives;
  }
  return mesh;
}

void write_mesh(const Mesh& mesh, const fs::path& path) {
  const FormatInfo* format = format_of(path);
  if (format == nullptr || !format->writable)
    fail(path, "unsupported extension '" + path.extension().string() + "' for writing (writable: " +
                   extension_list(true) + ")");
  write_checked(mesh, path, *format);
}

void tag_parts_by_geometry(Mesh& mesh) {
  mesh.parts.assign(mesh.num_triangles(), Part::afterbody);
  if (mesh.vertices_B.empty()) return;
  constexpr double kRadiusTieRel = 1e-9;
  constexpr double kBaseDepthOfLength = 0.05;
  const double cos_1deg = std::cos(kDeg);

  double r2_max = 0.0;
  double x_min = mesh.vertices_B.front().x();
  double x_front = x_min;
  for (const Eigen::Vector3d& v : mesh.vertices_B) {
    r2_max = std::max(r2_max, v.y() * v.y() + v.z() * v.z());
    x_min = std::min(x_min, v.x());
    x_front = std::max(x_front, v.x());
  }
  double x_station = -std::numeric_limits<double>::infinity();
  const double r2_tie = r2_max * (1.0 - 2.0 * kRadiusTieRel);
  for (const Eigen::Vector3d& v : mesh.vertices_B)
    if (v.y() * v.y() + v.z() * v.z() >= r2_tie) x_station = std::max(x_station, v.x());
  const double x_base = x_min + kBaseDepthOfLength * (x_front - x_min);

  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    const Eigen::Vector3d n = mesh.doubled_area_normal(f);
    const double length = n.norm();
    if (length == 0.0) continue;
    const double n_x = n.x() / length;
    const double x_centroid = (mesh.corner(f, 0).x() + mesh.corner(f, 1).x() + mesh.corner(f, 2).x()) / 3.0;
    if (x_centroid >= x_station && n_x > 0.0)
      mesh.parts[f] = Part::heat_shield;
    else if (n_x < -cos_1deg && x_centroid <= x_base)
      mesh.parts[f] = Part::base;
  }
}

}  // namespace capsule::geometry
