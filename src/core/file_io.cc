#include "safevln/core/file_io.h"

#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "safevln/core/error.h"

namespace safevln {
namespace {
bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
bool IsGzip(const std::string& b) {
  return b.size() >= 2 && static_cast<unsigned char>(b[0]) == 0x1f &&
         static_cast<unsigned char>(b[1]) == 0x8b;
}
}  // namespace

std::string ReadFileBytes(const std::string& path) {
  // A directory opens as an ifstream on Linux and then reads as zero bytes.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) ThrowInput(path, "", "is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowInput(path, "", std::string("cannot open file: ") + std::strerror(errno));
  std::ostringstream ss;
  if (in.peek() != std::ifstream::traits_type::eof()) ss << in.rdbuf();
  if (in.bad() || !ss) ThrowInput(path, "", "read failed");
  std::string bytes = ss.str();
  if (IsGzip(bytes)) return Gunzip(bytes, path);
  return bytes;
}

std::string Gzip(const std::string& raw) {
  z_stream zs{};
  // windowBits 15 + 16 selects the gzip wrapper; mtime stays 0 so output is byte-identical.
  if (deflateInit2(&zs, Z_BEST_COMPRESSION, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw std::runtime_error("deflateInit2 failed");
  }
  std::string out;
  out.resize(deflateBound(&zs, raw.size()) + 32);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
  zs.avail_in = static_cast<uInt>(raw.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw std::runtime_error("deflate failed");
  return out;
}

std::string Gunzip(const std::string& gz, const std::string& path_for_errors) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw std::runtime_error("inflateInit2 failed");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(gz.data()));
  zs.avail_in = static_cast<uInt>(gz.size());
  std::string out;
  char buf[1 << 16];
  int rc = Z_OK;
  while (rc == Z_OK) {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof(buf);
    rc = inflate(&zs, Z_NO_FLUSH);
    out.append(buf, sizeof(buf) - zs.avail_out);
    if (rc == Z_BUF_ERROR && zs.avail_in == 0) break;
  }
  inflateEnd(&zs);
  if (rc != Z_STREAM_END) {
    ThrowInput(path_for_errors, "gzip",
               rc == Z_BUF_ERROR || rc == Z_OK ? "truncated gzip stream" : "corrupt gzip data");
  }
  return out;
}

void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  const std::string data = EndsWith(path, ".gz") ? Gzip(bytes) : bytes;
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) ThrowInput(path, "", std::string("cannot write file: ") + std::strerror(errno));
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      ThrowInput(path, "", "write failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    ThrowInput(path, "", std::string("rename failed: ") + std::strerror(errno));
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  try {
    return nlohmann::json::parse(bytes);
  } catch (const nlohmann::json::parse_error& e) {
    ThrowInput(path, "json", "malformed JSON at byte " + std::to_string(e.byte));
  } catch (const nlohmann::json::out_of_range&) {
    ThrowInput(path, "json", "a number does not fit in a double");  // e.g. 1e400
  }
}

void WriteJsonFile(const std::string& path, const nlohmann::json& j, int indent) {
  WriteFileAtomic(path, j.dump(indent) + (indent >= 0 ? "\n" : ""));
}

// The error_code overload: a name the file system refuses (too long, a component that is a
// file) does not exist rather than throwing filesystem_error.
bool FileExists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

void MakeDirs(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) ThrowInput(path, "", "cannot create directory: " + ec.message());
}

}  // namespace safevln
