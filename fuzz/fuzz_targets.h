// The byte-level entry of every fuzz target: the real reader called on a buffer. Shared by the libFuzzer
// programs (fuzz_<name>.cpp) and the corpus replay test (tests/io/test_corpus.cpp), so CI replays
// tests/corpus/<name>/ through exactly the calls the fuzzer made.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace tinopt::fuzz {

// Each throws tinopt::Error for bad input; anything else (another exception, a crash, a sanitizer report,
// a hang, a huge allocation) is a finding.
void text(std::string_view bytes);     // text points (XYZ/CSV/PTS), parse_text_points
void las(std::string_view bytes);      // LAS header, VLRs, EVLRs, CRS records and point records, read_las_points
void laz(std::string_view bytes);      // LAZ (laszip VLR, chunk table, decoders) through read_las_points
// The LAZ decoder alone, from memory: u16 record length, u32 point count (at most 2^20), u16 VLR length,
// u32 point data offset, the laszip VLR payload, then the file's bytes from that offset (the chunk-table
// offset first) to its first EVLR or its end (fuzz/laz_chunks_seed.py makes these from LAZ files).
void laz_chunks(std::string_view bytes);
void ply(std::string_view bytes);      // read_tin(istream, Ply): ASCII and binary PLY
void obj(std::string_view bytes);      // read_tin(istream, Obj)
void off(std::string_view bytes);      // read_tin(istream, Off)
void landxml(std::string_view bytes);  // read_tin(istream, LandXml)
void levels(std::string_view bytes);   // the --levels option text
void classes(std::string_view bytes);  // the --classes option text
void crs(std::string_view bytes);      // the --crs option text (crs_from_user_input)
void tile_points(std::string_view bytes);  // a tiled job's tile file: read_tile_header, read_tile_cells
void tile_originals(std::string_view bytes);  // a tile's lon/lat as read: read_tile_originals
void tile_share(std::string_view bytes);   // a tile's result: read_tile_share
void tile_constraints(std::string_view bytes);  // a tiled job's lines: read_tile_constraints
void pieces(std::string_view bytes);       // a tile's contour pieces: read_pieces
void manifest(std::string_view bytes);     // a tiled job's manifest.json: parse_tile_job

struct Target {
  std::string_view name;  // the program fuzz_<name>, the folder tests/corpus/<name>/
  void (*run)(std::string_view bytes);
};
const std::vector<Target>& targets();

// libFuzzer's callback: runs `run` on the bytes; tinopt::Error is the expected outcome for bad input.
int one_input(void (*run)(std::string_view), const std::uint8_t* data, std::size_t size);

}  // namespace tinopt::fuzz
