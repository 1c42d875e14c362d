// Internal to io/ply: the PLY scalar types, their names and sizes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "io/ply/ply.hpp"

namespace vantage::io::ply_detail {

enum class Scalar : std::uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };

inline std::size_t scalar_size(Scalar t) {
  switch (t) {
    case Scalar::i8:
    case Scalar::u8: return 1;
    case Scalar::i16:
    case Scalar::u16: return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32: return 4;
    case Scalar::f64: return 8;
  }
  return 0;
}

inline bool is_integer(Scalar t) { return t != Scalar::f32 && t != Scalar::f64; }

// Both the original names (Turk 1994) and the sized aliases.
inline std::optional<Scalar> scalar_from_name(std::string_view s) {
  if (s == "char" || s == "int8") return Scalar::i8;
  if (s == "uchar" || s == "uint8") return Scalar::u8;
  if (s == "short" || s == "int16") return Scalar::i16;
  if (s == "ushort" || s == "uint16") return Scalar::u16;
  if (s == "int" || s == "int32") return Scalar::i32;
  if (s == "uint" || s == "uint32") return Scalar::u32;
  if (s == "float" || s == "float32") return Scalar::f32;
  if (s == "double" || s == "float64") return Scalar::f64;
  return std::nullopt;
}

inline std::string_view scalar_name(Scalar t) {
  switch (t) {
    case Scalar::i8: return "char";
    case Scalar::u8: return "uchar";
    case Scalar::i16: return "short";
    case Scalar::u16: return "ushort";
    case Scalar::i32: return "int";
    case Scalar::u32: return "uint";
    case Scalar::f32: return "float";
    case Scalar::f64: return "double";
  }
  return "?";
}

// The column a vertex property of type t is read into (char/short widen to int32).
inline PlyColumn column_for(Scalar t) {
  switch (t) {
    case Scalar::u8: return std::vector<std::uint8_t>{};
    case Scalar::u16: return std::vector<std::uint16_t>{};
    case Scalar::i8:
    case Scalar::i16:
    case Scalar::i32: return std::vector<std::int32_t>{};
    case Scalar::u32: return std::vector<std::uint32_t>{};
    case Scalar::f32: return std::vector<float>{};
    case Scalar::f64: return std::vector<double>{};
  }
  return std::vector<float>{};
}

}  // namespace vantage::io::ply_detail
