// The target specification a person gives: box height, which colour plays
// which role, and how the tape is laid on the box top.  Parsed from a small
// flat JSON object, e.g.
//   {"height_mm":90,"front":"pink","back":"blue","side":"yellow",
//    "tape_width_mm":20,"end_inset_mm":10,"edge_inset_mm":5}
// Roles come only from these names matched against the .col class names,
// never from colour index order.
//
// Robot-side: no exceptions, no heap.  Errors are returned as text that
// names the file, the line/column and the field at fault.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hakobu::vision {

// The three lines on the box top.
enum class LineRole : std::uint8_t { kFront = 0, kBack = 1, kSide = 2, kNone = 3 };
constexpr std::size_t kNumRoles = 3;

struct TargetSpec {
  static constexpr std::size_t kNameLen = 32;
  float height_mm = 0;        // box height, floor to top face (mm)
  char front[kNameLen] = {};  // colour name of the front line (.col name)
  char back[kNameLen] = {};   // colour name of the back line
  char side[kNameLen] = {};   // colour name of the width-wise line
  float tape_width_mm = 0;    // width of the tape (mm)
  float end_inset_mm = 0;     // how far the front/back lines stop short of the box ends (mm)
  float edge_inset_mm = 0;    // how far the front/back lines' outer edges sit in from the long edges (mm)

  const char* name(LineRole r) const;
  // Box width from the distance between the front and back lines' centrelines.
  float widthFromSeparation(float separation_mm) const {
    return separation_mm + 2 * edge_inset_mm + tape_width_mm;
  }
  // Distance between the line centrelines for a box of width w.
  float separationFromWidth(float width_mm) const {
    return width_mm - 2 * edge_inset_mm - tape_width_mm;
  }
  // Box length from the length of a front/back line (tape end to tape end).
  float lengthFromLine(float line_mm) const { return line_mm + 2 * end_inset_mm; }
  float lineFromLength(float length_mm) const { return length_mm - 2 * end_inset_mm; }
};

struct SpecError {
  char text[200] = {};
};

// Parses and checks the JSON text of a target spec.  `file` names the
// source in error messages.  Every field is required; unknown fields,
// duplicates, wrong types, trailing text and out-of-range values are errors.
bool parseTargetSpec(const char* text, std::size_t len, const char* file, TargetSpec* out,
                     SpecError* err);

// The spec the robot assumes when the stick has none (TARGET.CFG absent):
// a 90 mm high box, pink front line, blue back, yellow side, 20 mm tape
// stopping 10 mm short of the ends and 5 mm in from the long edges.
TargetSpec defaultTargetSpec();

// Reads a small configuration file whole into buf (at most cap - 1 bytes;
// *n: its length).  Errors name the file and, for one too large or not
// there, `what` it should have been.
bool readConfigFile(const char* path, const char* what, char* buf, std::size_t cap, std::size_t* n,
                    SpecError* err);

// Reads and parses the spec file at `path` (at most 4 KB).
bool loadTargetSpec(const char* path, TargetSpec* out, SpecError* err);

// Checks the values of a spec built from console/API parameters.
bool checkTargetSpec(const TargetSpec& spec, const char* file, SpecError* err);

// Colour index -> role, built by matching the spec's names against the .col
// class names (index i has name names[i]).  A name the .col does not list,
// or two roles on one colour, is an error.
struct RoleTable {
  static constexpr std::size_t kMaxColours = 256;
  LineRole role[kMaxColours];
  std::uint8_t colour[kNumRoles];   // colour index of each role
  LineRole of(std::uint8_t colour_index) const { return role[colour_index]; }
};
bool bindRoles(const TargetSpec& spec, const char* const* names, std::size_t num_names,
               const char* col_file, RoleTable* out, SpecError* err);

}  // namespace hakobu::vision
