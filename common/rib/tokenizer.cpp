#include "common/rib/tokenizer.h"

#include <zlib.h>

#include <cctype>
#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace reyes {

void RibTokenizer::skip_space_and_comments() {
  while (pos_ < text_.size()) {
    char c = text_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++pos_;
    } else if (c == '#') {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      return;
    }
  }
}

RibToken RibTokenizer::next() {
  skip_space_and_comments();
  RibToken tok;
  tok.line = line_;
  if (pos_ >= text_.size()) return tok;
  unsigned char c = static_cast<unsigned char>(text_[pos_]);
  if (c == '[') {
    ++pos_;
    tok.kind = RibToken::Kind::ArrayBegin;
    return tok;
  }
  if (c == ']') {
    ++pos_;
    tok.kind = RibToken::Kind::ArrayEnd;
    return tok;
  }
  if (c == '"') return read_string();
  if (c >= 0x80) {
    tok.kind = RibToken::Kind::Error;
    tok.text = "binary RIB is not supported (byte 0x" + std::to_string(c) + " in ASCII RIB)";
    pos_ = text_.size();
    return tok;
  }
  if (std::isalnum(c) || c == '-' || c == '+' || c == '.' || c == '_') return read_number_or_name();
  tok.kind = RibToken::Kind::Error;
  tok.text = std::string("unexpected character '") + static_cast<char>(c) + "'";
  ++pos_;
  return tok;
}

RibToken RibTokenizer::read_string() {
  RibToken tok;
  tok.line = line_;
  tok.kind = RibToken::Kind::String;
  ++pos_;  // opening quote
  while (pos_ < text_.size()) {
    char c = text_[pos_++];
    if (c == '"') return tok;
    if (c == '\n') ++line_;
    if (c == '\\' && pos_ < text_.size()) {
      char e = text_[pos_++];
      switch (e) {
        case 'n':
          tok.text += '\n';
          break;
        case 't':
          tok.text += '\t';
          break;
        case 'r':
          tok.text += '\r';
          break;
        case 'b':
          tok.text += '\b';
          break;
        case 'f':
          tok.text += '\f';
          break;
        case '\n':
          ++line_;
          break;  // line continuation
        default:
          if (e >= '0' && e <= '7') {
            int v = e - '0';
            for (int k = 0;
                 k < 2 && pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '7'; ++k)
              v = v * 8 + (text_[pos_++] - '0');
            tok.text += static_cast<char>(v);
          } else {
            tok.text += e;
          }
      }
      continue;
    }
    tok.text += c;
  }
  tok.kind = RibToken::Kind::Error;
  tok.text = "unterminated string (opened on line " + std::to_string(tok.line) + ")";
  return tok;
}

RibToken RibTokenizer::read_number_or_name() {
  RibToken tok;
  tok.line = line_;
  size_t start = pos_;
  while (pos_ < text_.size()) {
    unsigned char c = static_cast<unsigned char>(text_[pos_]);
    if (std::isspace(c) || c == '[' || c == ']' || c == '"' || c == '#') break;
    ++pos_;
  }
  std::string_view word(text_.data() + start, pos_ - start);
  unsigned char first = static_cast<unsigned char>(word[0]);
  if (std::isdigit(first) || first == '-' || first == '+' || first == '.') {
    std::string_view w = word;
    if (w[0] == '+') w.remove_prefix(1);
    double v = 0.0;
    auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || ptr != w.data() + w.size()) {
      tok.kind = RibToken::Kind::Error;
      tok.text = "malformed number '" + std::string(word) + "'";
      return tok;
    }
    tok.kind = RibToken::Kind::Number;
    tok.number = v;
    return tok;
  }
  tok.kind = RibToken::Kind::Name;
  tok.text = std::string(word);
  return tok;
}

static std::string inflate_gzip(const std::string& data, const std::string& path,
                                size_t max_bytes) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw std::runtime_error(path + ": cannot start zlib");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  std::string out;
  char buf[1 << 16];
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof(buf);
    rc = inflate(&zs, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      inflateEnd(&zs);
      throw std::runtime_error(path + ": corrupt gzip data");
    }
    out.append(buf, sizeof(buf) - zs.avail_out);
    if (out.size() > max_bytes) {
      inflateEnd(&zs);
      throw std::runtime_error(path + ": inflated RIB exceeds limit \"ribbytes\" (" +
                               std::to_string(max_bytes) + " bytes)");
    }
    if (rc == Z_OK && zs.avail_in == 0 && zs.avail_out != 0) break;  // truncated input
  }
  inflateEnd(&zs);
  if (rc != Z_STREAM_END) throw std::runtime_error(path + ": truncated gzip data");
  return out;
}

std::string read_rib_file(const std::string& path, size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string data = ss.str();
  if (data.size() >= 2 && static_cast<unsigned char>(data[0]) == 0x1f &&
      static_cast<unsigned char>(data[1]) == 0x8b)
    return inflate_gzip(data, path, max_bytes);
  if (data.size() > max_bytes)
    throw std::runtime_error(path + ": RIB exceeds limit \"ribbytes\" (" +
                             std::to_string(max_bytes) + " bytes)");
  return data;
}

}  // namespace reyes
