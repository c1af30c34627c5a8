#include "common/sl/check.h"

#include <unordered_map>

#include "common/sl/builtins.h"

namespace reyes::sl {

const std::vector<GlobalVar>& global_variables() {
  static const std::vector<GlobalVar> kGlobals = {
      {"P", Base::Point, true},      {"dPdu", Base::Vector, true}, {"dPdv", Base::Vector, true},
      {"N", Base::Normal, true},     {"Ng", Base::Normal, true},   {"I", Base::Vector, true},
      {"E", Base::Point, false},     {"u", Base::Float, true},     {"v", Base::Float, true},
      {"du", Base::Float, false},    {"dv", Base::Float, false},   {"s", Base::Float, true},
      {"t", Base::Float, true},      {"L", Base::Vector, true},    {"Cl", Base::Color, true},
      {"Ol", Base::Color, true},     {"Cs", Base::Color, true},    {"Os", Base::Color, true},
      {"Ci", Base::Color, true},     {"Oi", Base::Color, true},    {"Ps", Base::Point, true},
      {"ncomps", Base::Float, false}, {"time", Base::Float, false}, {"dtime", Base::Float, false},
      {"dPdtime", Base::Vector, true}, {"alpha", Base::Float, true}, {"PI", Base::Float, false},
  };
  return kGlobals;
}

int conversion_cost(const Type& from, const Type& to) {
  if (from.array_len != to.array_len && !(to.array_len < 0 && from.array_len > 0)) return -1;
  if (from.base == to.base) return 0;
  if (from.base == Base::Bool && to.base == Base::Float) return 1;
  if (from.base == Base::Float && to.base == Base::Bool) return 1;
  if (is_spatial(from.base) && is_spatial(to.base)) return 1;
  if (from.base == Base::Float && (is_triple(to.base) || to.base == Base::Matrix)) return 2;
  if (is_triple(from.base) && is_triple(to.base)) return 3;  // colour <-> point: lenient
  return -1;
}

namespace {

Type T(Base b) { return Type{b, 0, false}; }

class Checker {
 public:
  Checker(CheckedShader& out, CompileLog& log) : out_(out), log_(log) {}

  void run() {
    push_scope();
    for (const GlobalVar& g : global_variables()) {
      VarSym* s = add_symbol(g.name, Type{g.base, 0, g.varying}, SymKind::Global, {});
      out_.globals.push_back(s);
    }
    for (auto& f : out_.file.functions) declare_function(f.get());
    for (auto& f : out_.file.functions) function(*f);
    if (out_.file.shader) function(*out_.file.shader);
    else log_.plain_error("no shader definition (surface, light, displacement, volume or imager)");
    pop_scope();
  }

 private:
  struct Scope {
    std::unordered_map<std::string, VarSym*> vars;
    std::vector<FuncDef*> funcs;
  };

  // ---- scopes
  void push_scope() { scopes_.emplace_back(); }
  void pop_scope() { scopes_.pop_back(); }
  VarSym* add_symbol(const std::string& name, Type t, SymKind k, SrcLoc at) {
    auto& vars = scopes_.back().vars;
    auto it = vars.find(name);
    if (it != vars.end() && k != SymKind::Global) {
      log_.error(at, "'" + name + "' is already declared in this scope");
    }
    out_.symbols.push_back(VarSym{name, t, k, false, at, func_});
    VarSym* s = &out_.symbols.back();
    vars[name] = s;
    return s;
  }
  VarSym* find_var(const std::string& name) const {
    for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
      auto f = it->vars.find(name);
      if (f != it->vars.end()) return f->second;
    }
    return nullptr;
  }
  void declare_function(FuncDef* f) { scopes_.back().funcs.push_back(f); }

  // ---- functions
  void function(FuncDef& f) {
    const FuncDef* saved = func_;
    f.parent = func_;
    func_ = &f;
    push_scope();
    for (Param& p : f.params) {
      if (p.init) expect_type(*p.init, p.type, "the default of '" + p.name + "'");
      for (auto& e : p.array_init) expect_type(*e, p.type.element(), "an element of '" + p.name + "'");
      check_array_init(p.at, p.name, p.type, p.array_init);
      SymKind k = f.shader != ShaderKind::None ? SymKind::ShaderParam : SymKind::FuncParam;
      p.sym = add_symbol(p.name, p.type, k, p.at);
      p.sym->output = p.output;
    }
    const int saved_loops = loops_;
    loops_ = 0;
    statement(*f.body, false);
    loops_ = saved_loops;
    pop_scope();
    func_ = saved;
  }

  void check_array_init(SrcLoc at, const std::string& name, Type& t, const std::vector<ExprPtr>& init) {
    if (init.empty()) return;
    if (!t.is_array()) {
      log_.error(at, "'" + name + "' is not an array; a {list} cannot initialise it");
      return;
    }
    if (t.array_len < 0) t.array_len = static_cast<int>(init.size());
    if (static_cast<int>(init.size()) != t.array_len)
      log_.error(at, "'" + name + "' has " + std::to_string(t.array_len) + " elements but " +
                         std::to_string(init.size()) + " initial values");
  }

  // ---- statements
  void statement(Stmt& s, bool new_scope = true) {
    switch (s.kind) {
      case StmtKind::Block:
        if (new_scope) push_scope();
        for (auto& c : s.body) statement(*c);
        if (new_scope) pop_scope();
        break;
      case StmtKind::Decl: declaration(s); break;
      case StmtKind::Expr: expr(*s.exprs[0]); break;
      case StmtKind::If:
        condition(*s.exprs[0]);
        for (auto& c : s.body) scoped(*c);
        break;
      case StmtKind::While:
        condition(*s.exprs[0]);
        loop_body(*s.body[0]);
        break;
      case StmtKind::For:
        if (s.exprs[0]) expr(*s.exprs[0]);
        if (s.exprs[1]) condition(*s.exprs[1]);
        if (s.exprs[2]) expr(*s.exprs[2]);
        loop_body(*s.body[0]);
        break;
      case StmtKind::Break:
      case StmtKind::Continue:
        if (s.level > loops_)
          log_.error(s.at, std::string(s.kind == StmtKind::Break ? "break" : "continue") + " " +
                               std::to_string(s.level) + " is not inside " +
                               std::to_string(s.level) + " loop(s)");
        break;
      case StmtKind::Return: return_stmt(s); break;
      case StmtKind::Illuminance:
      case StmtKind::Illuminate:
      case StmtKind::Solar: light_stmt(s); break;
      case StmtKind::Function:
        declare_function(s.func.get());
        function(*s.func);
        break;
      case StmtKind::Empty: break;
    }
  }
  void scoped(Stmt& s) {
    push_scope();
    statement(s, false);
    pop_scope();
  }
  void loop_body(Stmt& s) {
    ++loops_;
    scoped(s);
    --loops_;
  }

  void declaration(Stmt& s) {
    for (DeclItem& it : s.items) {
      Type t = s.decl_type;
      t.array_len = it.array_len;
      if (s.is_extern) {
        VarSym* outer = find_var(it.name);
        if (!outer) {
          log_.error(it.at, "extern '" + it.name + "' names no variable of an enclosing scope");
          continue;
        }
        if (outer->type.base != t.base)
          log_.error(it.at, "extern '" + it.name + "' is declared " + type_name(t) +
                                " but the variable is " + type_name(outer->type));
        scopes_.back().vars[it.name] = outer;
        it.sym = outer;
        continue;
      }
      if (it.init) expect_type(*it.init, t, "the initial value of '" + it.name + "'");
      for (auto& e : it.array_init) expect_type(*e, t.element(), "an element of '" + it.name + "'");
      check_array_init(it.at, it.name, t, it.array_init);
      if (t.array_len < 0) log_.error(it.at, "array '" + it.name + "' needs a size");
      it.sym = add_symbol(it.name, t, SymKind::Local, it.at);
      it.sym->output = s.is_output;
    }
  }

  void return_stmt(Stmt& s) {
    if (!func_ || func_->shader != ShaderKind::None) {
      if (!s.exprs.empty()) log_.error(s.at, "a shader's return takes no value");
      return;
    }
    if (func_->ret.base == Base::Void) {
      if (!s.exprs.empty()) log_.error(s.at, "void function '" + func_->name + "' returns a value");
      return;
    }
    if (s.exprs.empty()) {
      log_.error(s.at, "function '" + func_->name + "' must return a " + type_name(func_->ret));
      return;
    }
    expect_type(*s.exprs[0], func_->ret, "the value returned by '" + func_->name + "'");
  }

  const FuncDef* shader_of() const {
    const FuncDef* f = func_;
    while (f && f->shader == ShaderKind::None) f = f->parent;
    return f;
  }

  void light_stmt(Stmt& s) {
    if (s.kind == StmtKind::Illuminance) {
      // An optional leading category string: by type, so a string variable works too.
      const bool has_cat = !s.exprs.empty() && s.exprs[0] && expr(*s.exprs[0]).base == Base::String;
      if (!has_cat) s.exprs.insert(s.exprs.begin(), nullptr);
    }
    const FuncDef* sh = shader_of();
    const bool in_light = sh && sh->shader == ShaderKind::Light;
    const char* what = s.kind == StmtKind::Illuminance ? "illuminance" : s.kind == StmtKind::Solar ? "solar" : "illuminate";
    if (s.kind == StmtKind::Illuminance && in_light)
      log_.error(s.at, "illuminance belongs in surface, volume or function code, not in a light shader");
    if (s.kind != StmtKind::Illuminance && sh && !in_light)
      log_.error(s.at, std::string(what) + " belongs in a light shader");
    // Expected argument types by position.
    std::vector<Base> want;
    if (s.kind == StmtKind::Illuminance) want = {Base::String, Base::Point, Base::Vector, Base::Float};
    else if (s.kind == StmtKind::Illuminate) want = {Base::Point, Base::Vector, Base::Float};
    else want = {Base::Vector, Base::Float};
    const size_t max_args = want.size();
    if (s.exprs.size() > max_args)
      log_.error(s.at, std::string(what) + " takes at most " + std::to_string(max_args) + " arguments");
    for (size_t i = 0; i < s.exprs.size() && i < want.size(); ++i)
      if (s.exprs[i]) expect_type(*s.exprs[i], T(want[i]), std::string("an argument of ") + what);
    const size_t first = s.kind == StmtKind::Illuminance ? 1 : 0;
    const size_t geo = s.exprs.size() > first ? s.exprs.size() - first : 0;
    if (s.kind == StmtKind::Illuminance && geo != 1 && geo != 3)
      log_.error(s.at, "illuminance takes a position, and optionally an axis and an angle");
    if (s.kind == StmtKind::Illuminate && geo != 1 && geo != 3)
      log_.error(s.at, "illuminate takes a position, and optionally an axis and an angle");
    if (s.kind == StmtKind::Solar && geo != 0 && geo != 2)
      log_.error(s.at, "solar takes no arguments, or an axis and an angle");
    scoped(*s.body[0]);
  }

  void condition(Expr& e) {
    Type t = expr(e);
    if (t.base != Base::Bool && t.base != Base::Float)
      log_.error(e.at, "a condition must be a comparison or a float, not " + type_name(t));
  }

  // ---- expressions
  void expect_type(Expr& e, const Type& want, const std::string& what) {
    Type got = expr(e, want.base);
    if (got.base == Base::Void && e.kind != ExprKind::Call) return;  // already reported
    if (conversion_cost(got, want) < 0)
      log_.error(e.at, what + " must be " + type_name(want) + ", not " + type_name(got));
  }

  Type set(Expr& e, Type t) {
    e.type = t;
    return t;
  }

  Type expr(Expr& e, Base hint = Base::Void) {
    switch (e.kind) {
      case ExprKind::Number: return set(e, T(Base::Float));
      case ExprKind::String: return set(e, T(Base::String));
      case ExprKind::Var: return variable(e);
      case ExprKind::Index: return index(e);
      case ExprKind::Call: return call(e, hint);
      case ExprKind::Cast: return cast(e);
      case ExprKind::Tuple: return tuple(e, hint);
      case ExprKind::Unary: return unary(e);
      case ExprKind::Binary: return binary(e);
      case ExprKind::Ternary: return ternary(e);
      case ExprKind::Assign: return assign(e);
      case ExprKind::IncDec: return incdec(e);
    }
    return set(e, T(Base::Void));
  }

  Type variable(Expr& e) {
    e.sym = find_var(e.name);
    if (!e.sym) {
      log_.error(e.at, "undeclared variable '" + e.name + "'");
      return set(e, T(Base::Void));
    }
    return set(e, e.sym->type);
  }

  Type index(Expr& e) {
    Type a = expr(*e.kids[0]);
    Type i = expr(*e.kids[1]);
    if (i.base != Base::Float) log_.error(e.kids[1]->at, "an array index must be a float");
    if (a.base == Base::String && !a.is_array()) return set(e, a);  // "map"[channel]
    if (!a.is_array()) {
      if (a.base != Base::Void) log_.error(e.at, "only arrays can be indexed, not " + type_name(a));
      return set(e, T(Base::Void));
    }
    return set(e, a.element());
  }

  Type tuple(Expr& e, Base hint) {
    for (auto& k : e.kids) expect_type(*k, T(Base::Float), "a component");
    if (e.kids.size() == 16) return set(e, T(Base::Matrix));
    return set(e, T(is_triple(hint) ? hint : Base::Point));
  }

  Type cast(Expr& e) {
    Expr& k = *e.kids[0];
    Type got = expr(k, e.cast_to);
    if (e.cast_to == Base::Matrix && got.base != Base::Matrix && got.base != Base::Float)
      log_.error(e.at, "a matrix is made from 16 values or one float, not " + type_name(got));
    else if (got.base == Base::Void || got.base == Base::String || got.base == Base::Matrix) {
      if (got.base != e.cast_to && got.base != Base::Void)
        log_.error(e.at, "cannot cast " + type_name(got) + " to " + base_name(e.cast_to));
    } else if (e.cast_to == Base::Float && got.base != Base::Float && got.base != Base::Bool) {
      log_.error(e.at, "cannot cast " + type_name(got) + " to float");
    } else if (e.cast_to == Base::String && got.base != Base::String) {
      log_.error(e.at, "cannot cast " + type_name(got) + " to string");
    }
    if (e.has_space && !(is_triple(e.cast_to) || e.cast_to == Base::Matrix))
      log_.error(e.at, std::string("a space name applies to a point, vector, normal, colour or "
                                   "matrix, not to ") + base_name(e.cast_to));
    return set(e, Type{e.cast_to, got.array_len, false});
  }

  Type unary(Expr& e) {
    Type t = expr(*e.kids[0]);
    if (e.name == "!") {
      if (t.base != Base::Bool && t.base != Base::Float)
        log_.error(e.at, "'!' needs a comparison, not " + type_name(t));
      return set(e, T(Base::Bool));
    }
    if (t.base == Base::String || t.base == Base::Bool || t.is_array())
      log_.error(e.at, "cannot negate " + type_name(t));
    return set(e, t);
  }

  static bool numeric(const Type& t) {
    return !t.is_array() && (t.base == Base::Float || is_triple(t.base) || t.base == Base::Matrix);
  }

  Type binary(Expr& e) {
    Type a = expr(*e.kids[0]), b = expr(*e.kids[1]);
    if (a.base == Base::Void || b.base == Base::Void) return set(e, T(Base::Void));
    const std::string& op = e.name;
    auto bad = [&]() {
      log_.error(e.at, "operator '" + op + "' cannot combine " + type_name(a) + " and " + type_name(b));
      return set(e, T(Base::Void));
    };
    if (op == "&&" || op == "||") {
      for (const Type* t : {&a, &b})
        if (t->base != Base::Bool && t->base != Base::Float) return bad();
      return set(e, T(Base::Bool));
    }
    if (op == "==" || op == "!=") {
      if (a.is_array() || b.is_array()) return bad();
      if (conversion_cost(a, b) < 0 && conversion_cost(b, a) < 0) return bad();
      return set(e, T(Base::Bool));
    }
    if (op == "<" || op == ">" || op == "<=" || op == ">=") {
      if ((a.base != Base::Float && a.base != Base::Bool) || (b.base != Base::Float && b.base != Base::Bool))
        return bad();
      return set(e, T(Base::Bool));
    }
    if (!numeric(a) || !numeric(b)) return bad();
    if (op == ".") {
      if (!is_triple(a.base) || !is_triple(b.base)) return bad();
      return set(e, T(Base::Float));
    }
    if (op == "^") {
      if (!is_triple(a.base) || !is_triple(b.base)) return bad();
      return set(e, T(a.base == Base::Color ? Base::Color : Base::Vector));
    }
    return set(e, T(arith_result(op, a.base, b.base)));
  }

  static Base arith_result(const std::string& op, Base a, Base b) {
    if (a == Base::Matrix || b == Base::Matrix) return Base::Matrix;
    if (a == Base::Float) return b;
    if (b == Base::Float) return a;
    if (a == Base::Point && b == Base::Point) return op == "-" ? Base::Vector : Base::Point;
    if (a == b) return a;
    if (a == Base::Color || b == Base::Color) return Base::Color;
    if (a == Base::Point || b == Base::Point) return Base::Point;
    return Base::Vector;
  }

  Type ternary(Expr& e) {
    condition(*e.kids[0]);
    Type a = expr(*e.kids[1]), b = expr(*e.kids[2]);
    if (a.base == Base::Void || b.base == Base::Void) return set(e, T(Base::Void));
    if (conversion_cost(b, a) >= 0 && a.base != Base::Float) return set(e, a);
    if (conversion_cost(a, b) >= 0) return set(e, b);
    log_.error(e.at, "the two results of '?:' differ: " + type_name(a) + " and " + type_name(b));
    return set(e, T(Base::Void));
  }

  bool lvalue(Expr& e) {
    if (e.kind == ExprKind::Var) return true;
    if (e.kind == ExprKind::Index && e.kids[0]->kind == ExprKind::Var) return true;
    log_.error(e.at, "the target of an assignment must be a variable or an array element");
    return false;
  }

  Type assign(Expr& e) {
    Type target = expr(*e.kids[0]);
    if (!lvalue(*e.kids[0]) || target.base == Base::Void) {
      expr(*e.kids[1]);
      return set(e, T(Base::Void));
    }
    Type value = expr(*e.kids[1], target.base);
    if (value.base == Base::Void) return set(e, T(Base::Void));
    if (e.name != "=") {
      if (!numeric(target) || !numeric(value)) {
        log_.error(e.at, "operator '" + e.name + "' cannot combine " + type_name(target) + " and " + type_name(value));
        return set(e, T(Base::Void));
      }
    }
    if (conversion_cost(value, target) < 0)
      log_.error(e.at, "cannot assign " + type_name(value) + " to " + type_name(target) +
                           (e.kids[0]->sym ? " '" + e.kids[0]->sym->name + "'" : ""));
    return set(e, target);
  }

  Type incdec(Expr& e) {
    Type t = expr(*e.kids[0]);
    if (!lvalue(*e.kids[0])) return set(e, T(Base::Void));
    if (t.base != Base::Float) log_.error(e.at, "'" + e.name + "' applies to a float");
    return set(e, t);
  }

  // ---- calls
  Type call(Expr& e, Base hint) {
    std::vector<Type> args;
    for (auto& k : e.kids) args.push_back(expr(*k));
    for (const Type& t : args)
      if (t.base == Base::Void) return set(e, T(Base::Void));
    if (const FuncDef* f = pick_user(e.name, args, hint)) {
      e.func = f;
      check_outputs_user(e, *f);
      return set(e, f->ret);
    }
    if (const Builtin* b = pick_builtin(e.name, args, hint)) {
      e.builtin = b;
      for (size_t i = 0; i < b->args.size() && i < e.kids.size(); ++i)
        if (b->args[i].output) lvalue(*e.kids[i]);
      return set(e, T(b->ret));
    }
    report_no_overload(e, args);
    return set(e, T(Base::Void));
  }

  void check_outputs_user(Expr& e, const FuncDef& f) {
    for (size_t i = 0; i < f.params.size(); ++i)
      if (f.params[i].output) lvalue(*e.kids[i]);
  }

  static int score(int cost, int acc) { return cost < 0 || acc < 0 ? -1 : acc + cost; }

  const FuncDef* pick_user(const std::string& name, const std::vector<Type>& args, Base hint) {
    const FuncDef* best = nullptr;
    int best_cost = 1 << 30;
    for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
      for (const FuncDef* f : it->funcs) {
        if (f->name != name || f->params.size() != args.size()) continue;
        int c = 0;
        for (size_t i = 0; i < args.size(); ++i) c = score(conversion_cost(args[i], f->params[i].type), c);
        if (c < 0) continue;
        if (hint != Base::Void && f->ret.base != hint) c += 10;
        if (c < best_cost) best = f, best_cost = c;
      }
      if (best) return best;  // inner scopes hide outer ones
    }
    return best;
  }

  const Builtin* pick_builtin(const std::string& name, const std::vector<Type>& args, Base hint) {
    const Builtin* best = nullptr;
    int best_cost = 1 << 30;
    for (const Builtin& b : builtins()) {
      if (b.name != name) continue;
      const size_t fixed = b.args.size();
      if (args.size() < fixed || (args.size() > fixed && !(b.flags & kVariadic))) continue;
      int c = 0;
      for (size_t i = 0; i < fixed; ++i) {
        Type want{b.args[i].base, b.args[i].array ? -1 : 0, false};
        int k = conversion_cost(args[i], want);
        if (b.args[i].output && k > 1) k = -1;  // an output must be of the type written
        c = score(k, c);
      }
      if (c < 0) continue;
      if (hint != Base::Void && b.ret != hint) c += 10;
      c = c * 64 + (b.flags & kVariadic ? 32 : 0) - static_cast<int>(fixed);
      if (c < best_cost) best = &b, best_cost = c;
    }
    return best;
  }

  void report_no_overload(Expr& e, const std::vector<Type>& args) {
    std::string sig = e.name + "(";
    for (size_t i = 0; i < args.size(); ++i) sig += (i ? ", " : "") + type_name(args[i]);
    sig += ")";
    bool known = false;
    for (const Builtin& b : builtins()) known |= b.name == e.name;
    for (const Scope& s : scopes_)
      for (const FuncDef* f : s.funcs) known |= f->name == e.name;
    if (known) log_.error(e.at, "no version of '" + e.name + "' takes " + sig);
    else log_.error(e.at, "unknown function '" + e.name + "'");
  }

  CheckedShader& out_;
  CompileLog& log_;
  std::vector<Scope> scopes_;
  const FuncDef* func_ = nullptr;
  int loops_ = 0;
};

}  // namespace

std::unique_ptr<CheckedShader> check(ShaderFile file, CompileLog& log) {
  auto out = std::make_unique<CheckedShader>();
  out->file = std::move(file);
  Checker(*out, log).run();
  return out;
}

}  // namespace reyes::sl
