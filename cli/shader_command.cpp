#include "cli/shader_command.h"

#include <cstdio>
#include <sstream>

#include "common/shading/vm.h"
#include "common/sl/compile.h"

namespace reyes {

namespace {

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
    else o += c;
  }
  return o;
}

std::string number(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", static_cast<double>(v));
  return b;
}

struct ParamInfo {
  std::string name, type, storage, text;  // text: the default as printed
  bool output = false;
  std::vector<float> values;
  std::string svalue;
  bool is_string = false;
};

// Evaluates every parameter's default on a one-point grid.
std::vector<ParamInfo> describe(const std::shared_ptr<const sl::Program>& p) {
  ShadingEnv env;
  env.n = 1;
  ShaderRun run(p, env);
  run.run_defaults();
  std::vector<ParamInfo> out;
  for (const sl::ProgramParam& prm : p->params) {
    ParamInfo pi;
    pi.name = prm.name;
    pi.type = sl::type_name(prm.type);
    pi.storage = prm.type.varying ? "varying" : "uniform";
    pi.output = prm.output;
    if (prm.type.base == sl::Base::String) {
      pi.is_string = true;
      pi.svalue = run.str(prm.reg);
      pi.text = "\"" + pi.svalue + "\"";
    } else {
      for (int c = 0; c < run.comps(prm.reg); ++c) pi.values.push_back(run.reg(prm.reg, c)[0]);
      if (pi.values.size() == 1) pi.text = number(pi.values[0]);
      else {
        pi.text = "[";
        for (size_t k = 0; k < pi.values.size(); ++k) pi.text += (k ? " " : "") + number(pi.values[k]);
        pi.text += "]";
      }
    }
    out.push_back(std::move(pi));
  }
  return out;
}

void print_json(const std::string& file, const sl::CompileResult& r, const std::vector<ParamInfo>& params) {
  std::ostringstream o;
  o << "{\"file\": \"" << json_escape(file) << "\", \"ok\": " << (r.program ? "true" : "false");
  if (r.program) {
    o << ", \"type\": \"" << sl::shader_kind_name(r.program->kind) << "\", \"name\": \""
      << json_escape(r.program->name) << "\", \"parameters\": [";
    for (size_t i = 0; i < params.size(); ++i) {
      const ParamInfo& p = params[i];
      o << (i ? ", " : "") << "{\"name\": \"" << json_escape(p.name) << "\", \"type\": \"" << p.type
        << "\", \"storage\": \"" << p.storage << "\", \"output\": " << (p.output ? "true" : "false")
        << ", \"default\": ";
      if (p.is_string) o << "\"" << json_escape(p.svalue) << "\"";
      else {
        o << "[";
        for (size_t k = 0; k < p.values.size(); ++k) o << (k ? ", " : "") << number(p.values[k]);
        o << "]";
      }
      o << "}";
    }
    o << "]";
  }
  o << ", \"messages\": [";
  for (size_t i = 0; i < r.messages.size(); ++i)
    o << (i ? ", " : "") << "{\"error\": " << (r.messages[i].error ? "true" : "false") << ", \"text\": \""
      << json_escape(r.messages[i].text) << "\"}";
  o << "]}\n";
  std::fputs(o.str().c_str(), stdout);
}

}  // namespace

int run_shader_check(const std::string& file, const std::vector<std::string>& include_dirs, bool json) {
  sl::CompileResult r = sl::compile_file(file, include_dirs);
  std::vector<ParamInfo> params;
  if (r.program) params = describe(r.program);
  if (json) {
    print_json(file, r, params);
    return r.program ? 0 : 1;
  }
  for (const sl::SlMessage& m : r.messages) std::fprintf(stderr, "%s\n", m.text.c_str());
  if (!r.program) return 1;
  std::printf("%s \"%s\"\n", sl::shader_kind_name(r.program->kind), r.program->name.c_str());
  for (const ParamInfo& p : params)
    std::printf("    %s%s %s %s = %s\n", p.output ? "output " : "", p.storage.c_str(), p.type.c_str(),
                p.name.c_str(), p.text.c_str());
  return 0;
}

}  // namespace reyes
