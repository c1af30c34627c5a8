#include "common/sl/builtins.h"

#include <sstream>

namespace reyes::sl {

namespace {

// One line per overload family: "ret name(args) [impl] [flags]". Type letters: f float,
// p point, v vector, n normal, c color, m matrix, s string; T stands for each of f, p, v,
// n, c in turn and S for each of p, v, n (one overload per letter); a trailing [] makes an
// array, a leading & an output argument; "..." ends a variadic list. Flags after the
// signature: "varying" (kVaryingResult), "spaces" (kSpaceArgs).
constexpr const char* kTable[] = {
    // math (15.1)
    "f radians(f)", "f degrees(f)", "f sin(f)", "f asin(f)", "f cos(f)", "f acos(f)",
    "f tan(f)", "f atan(f)", "f atan(f,f) atan2", "f sinh(f)", "f cosh(f)", "f tanh(f)",
    "T pow(T,f) pow", "T pow(T,T) pow", "T exp(T)", "T sqrt(T)", "T inversesqrt(T)",
    "T log(T)", "f log(f,f) logb", "T mod(T,f) mod", "T mod(T,T) mod", "T abs(T)",
    "T sign(T)", "T floor(T)", "T ceil(T)", "T round(T)", "T min(T,T)", "T max(T,T)",
    "T min(T,T,T) min3", "T max(T,T,T) max3",
    "T clamp(T,T,T)", "T clamp(T,f,f) clamp", "T mix(T,T,f) mix", "T mix(T,T,T) mix",
    "T step(T,T)", "f step(f,f)", "T smoothstep(T,T,T)", "f smoothstep(f,f,f)",
    "f filterstep(f,f ...) varying", "f filterstep(f,f,f ...) filterstep2 varying",
    "T spline(f,T,T,T,T ...) spline", "T spline(s,f,T,T,T,T ...) spline",
    "T spline(f,T[]) spline", "T spline(s,f,T[]) spline",
    "T Du(T) varying", "T Dv(T) varying", "T Deriv(T,f) varying",
    "T random() varying", "T noise(f)", "T noise(f,f)", "T noise(S)", "T noise(S,f)",
    "T pnoise(f,f)", "T pnoise(f,f,f,f)", "T pnoise(S,S)", "T pnoise(S,f,S,f)",
    "T cellnoise(f)", "T cellnoise(f,f)", "T cellnoise(S)", "T cellnoise(S,f)",
    // geometry (15.2)
    "f xcomp(S)", "f ycomp(S)", "f zcomp(S)", "v setxcomp(&S,f)", "v setycomp(&S,f)",
    "v setzcomp(&S,f)", "f length(S)", "S normalize(S)", "f distance(p,p)",
    "f ptlined(p,p,p)", "p rotate(p,f,p,p)", "f area(p) varying", "S faceforward(S,S)",
    "S faceforward(S,S,S) faceforward3", "v reflect(v,v)", "v refract(v,v,f)",
    "v fresnel(v,v,f,&f,&f) fresnel", "v fresnel(v,v,f,&f,&f,&v,&v) fresnel",
    "p transform(s,p) spaces", "p transform(s,s,p) spaces", "p transform(m,p)",
    "p transform(s,m,p) spaces",
    "v vtransform(s,v) spaces", "v vtransform(s,s,v) spaces", "v vtransform(m,v)",
    "n ntransform(s,n) spaces", "n ntransform(s,s,n) spaces", "n ntransform(m,n)",
    "f depth(p)", "n calculatenormal(p) varying",
    // colour (15.3)
    "f comp(c,f)", "f comp(S,f)", "c setcomp(&c,f,f)", "v setcomp(&S,f,f)",
    "c ctransform(s,c) spaces", "c ctransform(s,s,c) spaces",
    // matrix (15.4)
    "f comp(m,f,f) mcomp", "m setcomp(&m,f,f,f) msetcomp", "f determinant(m)",
    "m translate(m,v)", "m rotate(m,f,v) mrotate", "m scale(m,p)",
    // string (15.5)
    "s concat(s,s ...)", "f printf(s ...)", "s format(s ...)", "f match(s,s)",
    // shading and lighting (15.6)
    "c ambient() varying", "c diffuse(n) varying", "c specular(n,v,f) varying",
    "c specularbrdf(v,n,v,f) varying", "c phong(n,v,f) varying", "c trace(p,v) varying",
    // texture (15.7): bound to the texture layer
    "f texture(s ...) ftexture varying", "c texture(s ...) ctexture varying",
    "f environment(s ...) fenvironment varying", "c environment(s ...) cenvironment varying",
    "f shadow(s ...) fshadow varying", "c shadow(s ...) cshadow varying",
    "p bump(s ...) bump varying", "f textureinfo(s,s,&f) textureinfo",
    "f textureinfo(s,s,&c) textureinfo", "f textureinfo(s,s,&p) textureinfo",
    "f textureinfo(s,s,&m) textureinfo", "f textureinfo(s,s,&s) textureinfo",
    "f textureinfo(s,s,&f[]) textureinfo", "T bake(s,f,f,T) bake",
    // message passing and state (15.8-15.9)
    "f atmosphere(s,&T) message varying", "f displacement(s,&T) message varying",
    "f lightsource(s,&T) message varying", "f surface(s,&T) message varying",
    "f incident(s,&T) message varying", "f opposite(s,&T) message varying",
    "f atmosphere(s,&s) message", "f displacement(s,&s) message", "f lightsource(s,&s) message",
    "f surface(s,&s) message",
    "f attribute(s,&T) attribute", "f attribute(s,&s) attribute", "f attribute(s,&f[]) attribute",
    "f attribute(s,&m) attribute", "f option(s,&T) option", "f option(s,&f[]) option",
    "f option(s,&s) option",
    "f rendererinfo(s,&T) rendererinfo", "f rendererinfo(s,&s) rendererinfo",
    "f rendererinfo(s,&f[]) rendererinfo",
    "f arraylength(T[]) arraylength", "f arraylength(s[]) arraylength",
};

Base letter(char c) {
  switch (c) {
    case 'f': return Base::Float;
    case 'p': return Base::Point;
    case 'v': return Base::Vector;
    case 'n': return Base::Normal;
    case 'c': return Base::Color;
    case 'm': return Base::Matrix;
    case 's': return Base::String;
    default: return Base::Void;
  }
}

// Expands one table line for one value of T and S.
Builtin expand(const std::string& line, char T, char S) {
  Builtin b;
  std::string ret_tok, rest;
  std::istringstream in(line);
  in >> ret_tok;
  std::getline(in, rest);
  auto subst = [&](char c) { return c == 'T' ? T : c == 'S' ? S : c; };
  b.ret = letter(subst(ret_tok[0]));
  size_t lp = rest.find('('), rp = rest.find(')');
  b.name = rest.substr(rest.find_first_not_of(' '), lp - rest.find_first_not_of(' '));
  std::string args = rest.substr(lp + 1, rp - lp - 1);
  std::istringstream as(args);
  for (std::string a; std::getline(as, a, ',');) {
    size_t s = a.find_first_not_of(' ');
    if (s == std::string::npos) continue;
    a = a.substr(s);
    if (a.size() >= 3 && a.find("...") != std::string::npos) {
      b.flags |= kVariadic;
      a = a.substr(0, a.find("..."));
      while (!a.empty() && a.back() == ' ') a.pop_back();
      if (a.empty()) continue;
    }
    BuiltinArg arg;
    if (a[0] == '&') {
      arg.output = true;
      a = a.substr(1);
    }
    arg.base = letter(subst(a[0]));
    arg.array = a.find("[]") != std::string::npos;
    b.args.push_back(arg);
  }
  std::istringstream tail(rest.substr(rp + 1));
  for (std::string w; tail >> w;) {
    if (w == "varying") b.flags |= kVaryingResult;
    else if (w == "spaces") b.flags |= kSpaceArgs;
    else b.impl = w;
  }
  if (b.impl.empty()) b.impl = b.name;
  return b;
}

std::vector<Builtin> build_table() {
  std::vector<Builtin> out;
  for (const char* line : kTable) {
    std::string l(line);
    std::string sig = l.substr(0, l.find(')'));
    const bool has_t = sig.find('T') != std::string::npos;
    const bool has_s = sig.find('S') != std::string::npos;
    const std::string ts = has_t ? "fpvnc" : "f", ss = has_s ? "pvn" : "p";
    for (char t : ts)
      for (char s : ss) out.push_back(expand(l, t, s));
  }
  return out;
}

}  // namespace

const std::vector<Builtin>& builtins() {
  // Immutable after construction (a function-local constant table).
  static const std::vector<Builtin> kBuiltins = build_table();
  return kBuiltins;
}

}  // namespace reyes::sl
