#pragma once
// Lexer: preprocessed shading-language text -> tokens. Follows the preprocessor's
// `#line N "file"` markers so that every token carries its original file and line.
#include <string>
#include <vector>

#include "common/sl/source.h"

namespace reyes::sl {

enum class Tok { Ident, Number, String, Punct, End };

struct Token {
  Tok kind = Tok::End;
  std::string text;  // identifier, punctuation, or the string's contents (escapes resolved)
  double number = 0;
  SrcLoc at;
};

// Appends lexical errors to `log`; the returned list always ends with an End token.
std::vector<Token> lex(const std::string& text, const std::string& first_file, CompileLog& log);

}  // namespace reyes::sl
