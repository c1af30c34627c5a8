#include "common/sl/parser.h"

#include <algorithm>
#include <stdexcept>

namespace reyes::sl {

namespace {

struct SyntaxError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Nesting beyond this (parentheses, operators, statements) is refused: every later stage
// walks the tree recursively, so its depth must stay bounded.
constexpr int kMaxNesting = 256;

bool shader_kind(const std::string& w, ShaderKind& k) {
  static constexpr struct { const char* n; ShaderKind k; } kKinds[] = {
      {"surface", ShaderKind::Surface},           {"light", ShaderKind::Light},
      {"displacement", ShaderKind::Displacement}, {"volume", ShaderKind::Volume},
      {"imager", ShaderKind::Imager},             {"transformation", ShaderKind::Transformation}};
  for (const auto& e : kKinds)
    if (w == e.n) {
      k = e.k;
      return true;
    }
  return false;
}

class Parser {
 public:
  Parser(const std::vector<Token>& t, CompileLog& log) : t_(t), log_(log) {}

  ShaderFile file() {
    ShaderFile f;
    while (!at_end()) {
      try {
        definition(f);
      } catch (const SyntaxError&) {
        sync_definition();
      }
    }
    return f;
  }

 private:
  // ---- tokens
  const Token& peek(int k = 0) const {
    size_t i = std::min(p_ + k, t_.size() - 1);
    return t_[i];
  }
  bool at_end() const { return peek().kind == Tok::End; }
  bool is(const char* punct, int k = 0) const {
    return peek(k).kind == Tok::Punct && peek(k).text == punct;
  }
  bool is_word(const char* w, int k = 0) const {
    return peek(k).kind == Tok::Ident && peek(k).text == w;
  }
  bool accept(const char* punct) {
    if (!is(punct)) return false;
    ++p_;
    return true;
  }
  const Token& next() {
    const Token& tk = peek();
    if (p_ < t_.size() - 1) ++p_;
    return tk;
  }
  [[noreturn]] void fail(const std::string& what) {
    const Token& tk = peek();
    std::string found = tk.kind == Tok::End      ? "end of file"
                        : tk.kind == Tok::String ? "string \"" + tk.text + "\""
                                                 : "'" + tk.text + "'";
    log_.error(tk.at, "expected " + what + ", found " + found);
    throw SyntaxError(what);
  }
  void expect(const char* punct) {
    if (!accept(punct)) fail(std::string("'") + punct + "'");
  }
  std::string ident(const char* what) {
    if (peek().kind != Tok::Ident) fail(what);
    return next().text;
  }
  bool is_type_word(int k = 0) const {
    Base b;
    return peek(k).kind == Tok::Ident && parse_base(peek(k).text, b);
  }
  bool starts_decl() const {
    int k = 0;
    while (is_word("extern", k) || is_word("output", k) || is_word("uniform", k) ||
           is_word("varying", k))
      ++k;
    return is_type_word(k);
  }

  void sync_definition() {
    int depth = 0;
    while (!at_end()) {
      const Token& tk = next();
      if (tk.kind != Tok::Punct) continue;
      if (tk.text == "{") ++depth;
      if (tk.text == "}" && --depth <= 0) return;
    }
  }
  void sync_statement() {
    int depth = 0;
    while (!at_end()) {
      if (is("}") && depth == 0) return;
      const Token& tk = next();
      if (tk.kind != Tok::Punct) continue;
      if (tk.text == "{") ++depth;
      if (tk.text == "}") --depth;
      if ((tk.text == ";" || tk.text == "}") && depth <= 0) return;
    }
  }

  // ---- definitions
  void definition(ShaderFile& f) {
    ShaderKind k;
    if (peek().kind == Tok::Ident && shader_kind(peek().text, k) && peek(1).kind == Tok::Ident &&
        is("(", 2)) {
      SrcLoc at = next().at;
      auto def = function_rest(at, k, Type{});
      if (f.shader) log_.error(at, "a file holds one shader; '" + f.shader->name + "' came first");
      f.shader = std::move(def);
      return;
    }
    f.functions.push_back(function_def());
  }

  std::unique_ptr<FuncDef> function_def() {
    SrcLoc at = peek().at;
    Type ret{Base::Void};
    if (is_word("uniform") || is_word("varying")) next();
    if (is_type_word()) {
      parse_base(next().text, ret.base);
    } else if (!(peek().kind == Tok::Ident && is("(", 1))) {
      fail("a shader or function definition");
    }
    return function_rest(at, ShaderKind::None, ret);
  }

  std::unique_ptr<FuncDef> function_rest(SrcLoc at, ShaderKind k, Type ret) {
    auto def = std::make_unique<FuncDef>();
    def->at = at;
    def->shader = k;
    def->ret = ret;
    def->name = ident("a name");
    expect("(");
    params(*def, k != ShaderKind::None);
    expect(")");
    if (!is("{")) fail("'{' to begin the body of '" + def->name + "'");
    def->body = block();
    return def;
  }

  // Parameter groups: [output] [uniform|varying] type name [= default], ... separated by
  // ';' (or ','; a type word after ',' starts a new group).
  void params(FuncDef& def, bool shader) {
    while (!is(")")) {
      bool output = false;
      Type t;
      t.varying = !shader;  // shader parameters are uniform unless declared varying
      while (is_word("output") || is_word("uniform") || is_word("varying")) {
        const std::string w = next().text;
        if (w == "output") output = true;
        else t.varying = (w == "varying");
      }
      if (!is_type_word()) fail("a parameter type");
      parse_base(next().text, t.base);
      for (;;) {
        Param p;
        p.at = peek().at;
        p.name = ident("a parameter name");
        p.type = t;
        p.output = output;
        if (accept("[")) {
          p.type.array_len = is("]") ? -1 : array_size();
          expect("]");
        }
        if (accept("=")) {
          if (is("{")) p.array_init = brace_list();
          else p.init = expr_no_comma();
        }
        def.params.push_back(std::move(p));
        if (accept(";")) break;
        if (is(")")) break;
        expect(",");
        if (starts_decl() || is(")")) break;
      }
    }
  }

  int array_size() {
    if (peek().kind != Tok::Number || peek().number < 1 || peek().number > 65536 ||
        peek().number != int(peek().number))
      fail("a positive whole array size");
    return static_cast<int>(next().number);
  }

  std::vector<ExprPtr> brace_list() {
    expect("{");
    std::vector<ExprPtr> v;
    if (!is("}")) {
      do v.push_back(expr_no_comma());
      while (accept(","));
    }
    expect("}");
    return v;
  }

  // ---- statements
  StmtPtr block() {
    auto s = std::make_unique<Stmt>();
    s->kind = StmtKind::Block;
    s->at = peek().at;
    expect("{");
    while (!is("}") && !at_end()) {
      try {
        s->body.push_back(statement());
      } catch (const SyntaxError&) {
        sync_statement();
      }
    }
    expect("}");
    return s;
  }

  StmtPtr make(StmtKind k, SrcLoc at) {
    auto s = std::make_unique<Stmt>();
    s->kind = k;
    s->at = at;
    return s;
  }

  StmtPtr statement() {
    Nest guard(*this);
    SrcLoc at = peek().at;
    if (is("{")) return block();
    if (accept(";")) return make(StmtKind::Empty, at);
    if (peek().kind == Tok::Ident) {
      const std::string& w = peek().text;
      if (w == "if") return if_stmt();
      if (w == "while") return while_stmt();
      if (w == "for") return for_stmt();
      if (w == "break" || w == "continue") return jump_stmt();
      if (w == "return") return return_stmt();
      if (w == "illuminance" || w == "illuminate" || w == "solar") return light_stmt();
      if (nested_function_ahead()) {
        auto s = make(StmtKind::Function, at);
        s->func = function_def();
        return s;
      }
      if (starts_decl()) return decl_stmt();
    }
    auto s = make(StmtKind::Expr, at);
    s->exprs.push_back(expr());
    expect(";");
    return s;
  }

  bool nested_function_ahead() const {
    int k = 0;
    if (is_word("uniform") || is_word("varying")) ++k;
    if (!is_type_word(k)) return false;
    return peek(k + 1).kind == Tok::Ident && is("(", k + 2);
  }

  StmtPtr if_stmt() {
    auto s = make(StmtKind::If, next().at);
    expect("(");
    s->exprs.push_back(expr());
    expect(")");
    s->body.push_back(statement());
    if (is_word("else")) {
      next();
      s->body.push_back(statement());
    }
    return s;
  }

  StmtPtr while_stmt() {
    auto s = make(StmtKind::While, next().at);
    expect("(");
    s->exprs.push_back(expr());
    expect(")");
    s->body.push_back(statement());
    return s;
  }

  StmtPtr for_stmt() {
    auto s = make(StmtKind::For, next().at);
    expect("(");
    s->exprs.push_back(is(";") ? nullptr : expr());
    expect(";");
    s->exprs.push_back(is(";") ? nullptr : expr());
    expect(";");
    s->exprs.push_back(is(")") ? nullptr : expr());
    expect(")");
    s->body.push_back(statement());
    return s;
  }

  StmtPtr jump_stmt() {
    const Token& w = next();
    auto s = make(w.text == "break" ? StmtKind::Break : StmtKind::Continue, w.at);
    if (peek().kind == Tok::Number) s->level = array_size();
    expect(";");
    return s;
  }

  StmtPtr return_stmt() {
    auto s = make(StmtKind::Return, next().at);
    if (!is(";")) s->exprs.push_back(expr());
    expect(";");
    return s;
  }

  // illuminance([category,] P [, axis, angle]) stmt; illuminate(P [, axis, angle]) stmt;
  // solar([axis, angle]) stmt.
  StmtPtr light_stmt() {
    const Token& w = next();
    StmtKind k = w.text == "illuminance"  ? StmtKind::Illuminance
                 : w.text == "illuminate" ? StmtKind::Illuminate
                                          : StmtKind::Solar;
    auto s = make(k, w.at);
    expect("(");
    std::vector<ExprPtr> args;
    if (!is(")")) {
      do args.push_back(expr_no_comma());
      while (accept(","));
    }
    expect(")");
    s->exprs = std::move(args);
    s->body.push_back(statement());
    return s;
  }

  StmtPtr decl_stmt() {
    auto s = make(StmtKind::Decl, peek().at);
    s->decl_type.varying = true;
    while (is_word("extern") || is_word("output") || is_word("uniform") || is_word("varying")) {
      const std::string w = next().text;
      if (w == "extern") s->is_extern = true;
      else if (w == "output") s->is_output = true;
      else s->decl_type.varying = (w == "varying");
    }
    parse_base(next().text, s->decl_type.base);
    do {
      DeclItem it;
      it.at = peek().at;
      it.name = ident("a variable name");
      if (accept("[")) {
        it.array_len = is("]") ? -1 : array_size();
        expect("]");
      }
      if (accept("=")) {
        if (is("{")) it.array_init = brace_list();
        else it.init = expr_no_comma();
      }
      s->items.push_back(std::move(it));
    } while (accept(","));
    expect(";");
    return s;
  }

  // ---- expressions
  ExprPtr node(ExprKind k, SrcLoc at) {
    auto e = std::make_unique<Expr>();
    e->kind = k;
    e->at = at;
    return e;
  }
  ExprPtr binary(const std::string& op, SrcLoc at, ExprPtr a, ExprPtr b) {
    auto e = node(ExprKind::Binary, at);
    e->name = op;
    e->kids.push_back(std::move(a));
    e->kids.push_back(std::move(b));
    return sized(std::move(e));
  }

  // A comma expression is not RSL; `expr` is an assignment expression.
  ExprPtr expr() { return expr_no_comma(); }

  ExprPtr expr_no_comma() {
    Nest guard(*this);
    ExprPtr lhs = ternary();
    for (const char* op : {"=", "+=", "-=", "*=", "/="}) {
      if (is(op)) {
        SrcLoc at = next().at;
        auto e = node(ExprKind::Assign, at);
        e->name = op;
        e->kids.push_back(std::move(lhs));
        e->kids.push_back(expr_no_comma());
        return sized(std::move(e));
      }
    }
    return lhs;
  }

  ExprPtr ternary() {
    ExprPtr c = logical_or();
    if (!is("?")) return c;
    auto e = node(ExprKind::Ternary, next().at);
    e->kids.push_back(std::move(c));
    e->kids.push_back(expr_no_comma());
    expect(":");
    e->kids.push_back(expr_no_comma());
    return sized(std::move(e));
  }

  template <class Next>
  ExprPtr left_assoc(std::initializer_list<const char*> ops, Next sub) {
    ExprPtr a = (this->*sub)();
    for (;;) {
      const char* hit = nullptr;
      for (const char* op : ops)
        if (is(op)) hit = op;
      if (!hit) return a;
      SrcLoc at = next().at;
      a = binary(hit, at, std::move(a), (this->*sub)());
    }
  }
  ExprPtr logical_or() { return left_assoc({"||"}, &Parser::logical_and); }
  ExprPtr logical_and() { return left_assoc({"&&"}, &Parser::equality); }
  ExprPtr equality() { return left_assoc({"==", "!="}, &Parser::relational); }
  ExprPtr relational() { return left_assoc({"<", ">", "<=", ">="}, &Parser::additive); }
  ExprPtr additive() { return left_assoc({"+", "-"}, &Parser::cross); }
  ExprPtr cross() { return left_assoc({"^"}, &Parser::multiplicative); }
  ExprPtr multiplicative() { return left_assoc({"*", "/"}, &Parser::dot); }
  ExprPtr dot() { return left_assoc({"."}, &Parser::unary); }

  ExprPtr unary() {
    Nest guard(*this);
    if (is("-") || is("!") || is("+")) {
      const Token& op = next();
      ExprPtr operand = unary();
      if (op.text == "+") return operand;
      auto e = node(ExprKind::Unary, op.at);
      e->name = op.text;
      e->kids.push_back(std::move(operand));
      return sized(std::move(e));
    }
    if (is("++") || is("--")) {
      const Token& op = next();
      auto e = node(ExprKind::IncDec, op.at);
      e->name = op.text;
      e->kids.push_back(unary());
      return sized(std::move(e));
    }
    if (is_type_word()) return cast();
    return postfix();
  }

  // type ["space"] operand: a cast, a triple or matrix constructor, or a return-type hint
  // for the call it applies to (`color noise(P)`).
  ExprPtr cast() {
    const Token& w = next();
    auto e = node(ExprKind::Cast, w.at);
    parse_base(w.text, e->cast_to);
    if (peek().kind == Tok::String) {
      e->has_space = true;
      e->str = next().text;
    }
    e->kids.push_back(unary());
    return sized(std::move(e));
  }

  ExprPtr postfix() {
    ExprPtr e = primary();
    for (;;) {
      if (is("[")) {
        auto ix = node(ExprKind::Index, next().at);
        ix->kids.push_back(std::move(e));
        ix->kids.push_back(expr());
        expect("]");
        e = sized(std::move(ix));
      } else if (is("++") || is("--")) {
        auto inc = node(ExprKind::IncDec, peek().at);
        inc->name = next().text;
        inc->postfix = true;
        inc->kids.push_back(std::move(e));
        e = sized(std::move(inc));
      } else {
        return e;
      }
    }
  }

  ExprPtr primary() {
    const Token& tk = peek();
    if (tk.kind == Tok::Number) {
      auto e = node(ExprKind::Number, tk.at);
      e->number = next().number;
      return e;
    }
    if (tk.kind == Tok::String) {
      auto e = node(ExprKind::String, tk.at);
      e->str = next().text;
      return e;
    }
    if (tk.kind == Tok::Ident) {
      auto e = node(ExprKind::Var, tk.at);
      e->name = next().text;
      if (!is("(")) return e;
      e->kind = ExprKind::Call;
      next();
      if (!is(")")) {
        do e->kids.push_back(expr_no_comma());
        while (accept(","));
      }
      expect(")");
      return sized(std::move(e));
    }
    if (is("(")) return paren();
    fail("an expression");
  }

  // (e) or a tuple (a, b, c) / 16 values for a matrix.
  ExprPtr paren() {
    SrcLoc at = next().at;
    ExprPtr first = expr_no_comma();
    if (accept(")")) return first;
    auto t = node(ExprKind::Tuple, at);
    t->kids.push_back(std::move(first));
    while (accept(",")) t->kids.push_back(expr_no_comma());
    expect(")");
    if (t->kids.size() != 3 && t->kids.size() != 16) {
      log_.error(at, "a parenthesised list has 3 values (a point, vector, normal or colour) or "
                     "16 (a matrix), not " + std::to_string(t->kids.size()));
      throw SyntaxError("tuple");
    }
    return sized(std::move(t));
  }

  // Counts one level of parser recursion for the guard's lifetime.
  struct Nest {
    Parser& p;
    explicit Nest(Parser& parser) : p(parser) {
      if (++p.nesting_ > kMaxNesting) {
        --p.nesting_;
        p.log_.error(p.peek().at, "nested more than " + std::to_string(kMaxNesting) + " levels deep");
        throw SyntaxError("nesting");
      }
    }
    ~Nest() { --p.nesting_; }
  };
  // Sets a node's depth from its children; refuses trees deeper than the limit.
  ExprPtr sized(ExprPtr e) {
    int d = 0;
    for (const auto& k : e->kids) d = std::max(d, k ? k->depth : 0);
    e->depth = d + 1;
    if (e->depth > kMaxNesting) {
      log_.error(e->at, "expression nested more than " + std::to_string(kMaxNesting) + " levels deep");
      throw SyntaxError("depth");
    }
    return e;
  }

  const std::vector<Token>& t_;
  CompileLog& log_;
  size_t p_ = 0;
  int nesting_ = 0;
};

}  // namespace

ShaderFile parse(const std::vector<Token>& tokens, CompileLog& log) {
  return Parser(tokens, log).file();
}

}  // namespace reyes::sl
