// Internal to io.cpp: one parser and one writer per file format. Parsers take the whole file
// and throw format::FormatError; io.cpp adds the file name and checks what all formats share
// (indices in range, finite coordinates, at least one face).
#pragma once

#include <string>
#include <string_view>

#include "hfb/mesh/io.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb::format {

PolygonSoup parse_obj(std::string_view text);
PolygonSoup parse_off(std::string_view text);
PolygonSoup parse_stl(std::string_view bytes);
PolygonSoup parse_ply(std::string_view bytes);

std::string write_obj(const Mesh& mesh);
std::string write_off(const Mesh& mesh);
std::string write_stl(const Mesh& mesh);
std::string write_ply(const Mesh& mesh);

}  // namespace hfb::format
