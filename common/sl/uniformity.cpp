#include "common/sl/uniformity.h"

#include <algorithm>
#include <map>
#include <set>

#include "common/sl/builtins.h"

namespace reyes::sl {

namespace {

class Inference {
  static constexpr int kAll = 1 << 30;

 public:
  Inference(Program& p, CompileLog& log) : p_(p), log_(log) {}

  void run() {
    for (int pass = 0; pass < 1000; ++pass) {
      changed_ = false;
      block(p_.body, false);
      for (const ProgramParam& prm : p_.params)
        if (prm.init_block >= 0) block(prm.init_block, false);
      if (!changed_) break;
    }
  }

 private:
  bool varying(int r) const { return r >= 0 && p_.regs[r].varying; }

  void make_varying(int r, SrcLoc at) {
    if (r < 0 || p_.regs[r].varying || p_.regs[r].kind == RegKind::Const) return;
    Reg& reg = p_.regs[r];
    if (reg.base == Base::String) {
      // Strings are kept one per grid: the value of the first point that sets it.
      if (warned_.insert(r).second)
        log_.warning(at, "string '" + reg.name + "' is set under varying control; it keeps one "
                         "value per grid");
      return;
    }
    reg.varying = true;
    changed_ = true;
  }

  // What a block's varying jumps reach: `loops` enclosing loops (a break or continue of
  // that level; a return leaves every loop) and, for a return, the function.
  struct Exits {
    int loops = 0;
    bool func = false;
    Exits& operator|=(const Exits& o) {
      loops = std::max(loops, o.loops);
      func = func || o.func;
      return *this;
    }
  };

  Exits block(int b, bool ctx) {
    Exits exits;
    if (b < 0) return exits;
    for (Instr& i : p_.blocks[b].code) exits |= instr(i, ctx);
    return exits;
  }

  Exits instr(Instr& i, bool ctx) {
    switch (i.op) {
      case Op::If: {
        const bool cv = ctx || varying(i.a);
        Exits e = block(i.blocks[0], cv);
        e |= block(i.blocks[1], cv);
        return e;
      }
      case Op::Loop: {
        bool& jumps = varying_exit_[&i];
        const bool cv = ctx || varying(i.a) || jumps;
        Exits inner = block(i.blocks[0], cv);
        inner |= block(i.blocks[1], cv);
        inner |= block(i.blocks[2], cv);
        if (inner.loops > 0 && !jumps) {
          jumps = true;
          changed_ = true;
        }
        if (inner.loops > 0 && inner.loops != kAll) --inner.loops;
        return inner;
      }
      case Op::Func: {
        bool& returns = varying_exit_[&i];
        Exits inner = block(i.blocks[0], ctx || returns);
        if (inner.func && !returns) {
          returns = true;
          changed_ = true;
        }
        return Exits{};
      }
      case Op::Break:
      case Op::Continue: return ctx ? Exits{i.level, false} : Exits{};
      case Op::Return: return ctx ? Exits{kAll, true} : Exits{};
      case Op::Illuminance:
      case Op::Illuminate:
      case Op::Solar:
        block(i.blocks[0], true);
        return Exits{};
      case Op::Copy:
        if (p_.regs[i.dst].kind == RegKind::Variable) {
          if (ctx || varying(i.a)) make_varying(i.dst, i.at);
        } else if (varying(i.a)) {
          make_varying(i.dst, i.at);
        }
        return Exits{};
      case Op::ElemSet:
        if (ctx || varying(i.b) || varying(i.c)) make_varying(i.a, i.at);
        return Exits{};
      case Op::Call: call(i); return Exits{};
      default:
        if (varying(i.a) || varying(i.b) || varying(i.c) || any_varying(i.args))
          make_varying(i.dst, i.at);
        return Exits{};
    }
  }

  bool any_varying(const std::vector<int>& regs) const {
    for (int r : regs)
      if (varying(r)) return true;
    return false;
  }

  void call(Instr& i) {
    const Builtin& b = builtins()[i.impl];
    const bool v = (b.flags & kVaryingResult) || any_varying(i.args) || varying(i.c);
    if (!v) return;
    make_varying(i.dst, i.at);
    for (size_t k = 0; k < b.args.size() && k < i.args.size(); ++k)
      if (b.args[k].output) make_varying(i.args[k], i.at);
  }

  Program& p_;
  CompileLog& log_;
  bool changed_ = false;
  std::map<const Instr*, bool> varying_exit_;
  std::set<int> warned_;
};

}  // namespace

void infer_uniformity(Program& p, CompileLog& log) { Inference(p, log).run(); }

}  // namespace reyes::sl
