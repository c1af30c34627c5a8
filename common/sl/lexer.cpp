#include "common/sl/lexer.h"

#include <cctype>
#include <cstdlib>

namespace reyes::sl {

namespace {

// Punctuators, longest first so that "<=" wins over "<".
constexpr const char* kPunct[] = {"+=", "-=", "*=", "/=", "==", "!=", "<=", ">=", "&&", "||",
                                  "++", "--", "+",  "-",  "*",  "/",  "^",  ".",  "=",  "<",
                                  ">",  "!",  "?",  ":",  ";",  ",",  "(",  ")",  "{",  "}",
                                  "[",  "]"};

class Lexer {
 public:
  Lexer(const std::string& text, const std::string& file, CompileLog& log)
      : s_(text), log_(log), file_(log.file_index(file)) {}

  std::vector<Token> run() {
    while (skip_space(), i_ < s_.size()) {
      if (at_line_start_ && s_[i_] == '#') {
        directive();
        continue;
      }
      at_line_start_ = false;
      token();
    }
    out_.push_back(Token{Tok::End, "end of file", 0, here()});
    return std::move(out_);
  }

 private:
  SrcLoc here() const { return SrcLoc{file_, line_, static_cast<int>(i_ - line_begin_) + 1}; }

  void newline() {
    ++line_;
    line_begin_ = i_ + 1;
    at_line_start_ = true;
  }

  void skip_space() {
    while (i_ < s_.size()) {
      char c = s_[i_];
      if (c == '\n') {
        newline();
        ++i_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++i_;
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '/') {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '*') {
        block_comment();
      } else {
        return;
      }
    }
  }

  void block_comment() {
    SrcLoc start = here();
    i_ += 2;
    while (i_ + 1 < s_.size() && !(s_[i_] == '*' && s_[i_ + 1] == '/')) {
      if (s_[i_] == '\n') newline();
      ++i_;
    }
    if (i_ + 1 >= s_.size()) {
      log_.error(start, "unterminated comment");
      i_ = s_.size();
      return;
    }
    i_ += 2;
  }

  // `#line N "file"` or `# N "file"` move the position; other directives (#pragma) are skipped.
  void directive() {
    size_t end = s_.find('\n', i_);
    if (end == std::string::npos) end = s_.size();
    std::string d = s_.substr(i_ + 1, end - i_ - 1);
    i_ = end;
    size_t p = d.find_first_not_of(" \t");
    if (p != std::string::npos && d.compare(p, 4, "line") == 0) p += 4;
    const char* c = d.c_str() + (p == std::string::npos ? d.size() : p);
    char* num_end = nullptr;
    long n = std::strtol(c, &num_end, 10);
    if (num_end == c) return;  // not a line marker
    size_t q1 = d.find('"'), q2 = d.rfind('"');
    if (q1 != std::string::npos && q2 > q1) file_ = log_.file_index(d.substr(q1 + 1, q2 - q1 - 1));
    line_ = static_cast<int>(n) - 1;  // the newline that ends the marker moves to line n
  }

  void token() {
    char c = s_[i_];
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return ident();
    if (std::isdigit(static_cast<unsigned char>(c)) ||
        (c == '.' && i_ + 1 < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_ + 1]))))
      return number();
    if (c == '"') return string();
    for (const char* p : kPunct) {
      size_t len = std::char_traits<char>::length(p);
      if (s_.compare(i_, len, p) == 0) {
        out_.push_back(Token{Tok::Punct, p, 0, here()});
        i_ += len;
        return;
      }
    }
    log_.error(here(), std::string("unexpected character '") + c + "'");
    ++i_;
  }

  void ident() {
    SrcLoc at = here();
    size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
      ++i_;
    out_.push_back(Token{Tok::Ident, s_.substr(b, i_ - b), 0, at});
  }

  void number() {
    SrcLoc at = here();
    const char* b = s_.c_str() + i_;
    char* e = nullptr;
    double v = std::strtod(b, &e);
    i_ += static_cast<size_t>(e - b);
    if (i_ < s_.size() && (s_[i_] == 'f' || s_[i_] == 'F')) ++i_;  // C-style 1.0f
    out_.push_back(Token{Tok::Number, std::string(b, static_cast<const char*>(e)), v, at});
  }

  void string() {
    SrcLoc at = here();
    std::string v;
    ++i_;
    while (i_ < s_.size() && s_[i_] != '"' && s_[i_] != '\n') {
      char c = s_[i_++];
      if (c == '\\' && i_ < s_.size()) c = escape(s_[i_++]);
      v += c;
    }
    if (i_ >= s_.size() || s_[i_] != '"') {
      log_.error(at, "unterminated string");
    } else {
      ++i_;
    }
    out_.push_back(Token{Tok::String, v, 0, at});
  }

  static char escape(char c) {
    switch (c) {
      case 'n': return '\n';
      case 't': return '\t';
      case 'r': return '\r';
      default: return c;
    }
  }

  const std::string& s_;
  CompileLog& log_;
  int file_;
  size_t i_ = 0, line_begin_ = 0;
  int line_ = 1;
  bool at_line_start_ = true;
  std::vector<Token> out_;
};

}  // namespace

std::vector<Token> lex(const std::string& text, const std::string& first_file, CompileLog& log) {
  return Lexer(text, first_file, log).run();
}

}  // namespace reyes::sl
