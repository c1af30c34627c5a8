#include "common/geometry/primvars.h"

namespace reyes {

size_t ClassCounts::of(StorageClass c) const {
  switch (c) {
    case StorageClass::Constant:
      return 1;
    case StorageClass::Uniform:
      return uniform;
    case StorageClass::Varying:
      return varying;
    case StorageClass::Vertex:
      return vertex;
    case StorageClass::FaceVarying:
      return facevarying;
  }
  return 1;
}

static const char* class_name(StorageClass c) {
  switch (c) {
    case StorageClass::Constant:
      return "constant";
    case StorageClass::Uniform:
      return "uniform";
    case StorageClass::Varying:
      return "varying";
    case StorageClass::Vertex:
      return "vertex";
    case StorageClass::FaceVarying:
      return "facevarying";
  }
  return "?";
}

std::vector<PrimVarInput> collect_primvars(const ParamList& params, const ClassCounts& counts,
                                           const Mat4& camera_from_object, const SourceLoc& loc,
                                           const std::string& request) {
  std::vector<PrimVarInput> out;
  const Mat4 object_from_camera = glm::inverse(camera_from_object);
  for (const Param& p : params.params()) {
    if (p.name == "P" || p.name == "Pw" || p.name == "Pz") continue;
    params.mark_used(p.name);
    if (p.decl.type == ParamType::String) continue;  // string primvars carry no interpolation
    PrimVarInput in;
    in.name = p.name;
    in.decl = p.decl;
    in.components = p.decl.components();
    size_t need = counts.of(p.decl.cls) * in.components;
    if (p.nums.size() != need)
      throw SceneError(loc, request,
                       "\"" + p.name + "\" has " + std::to_string(p.nums.size()) + " values; " +
                           class_name(p.decl.cls) + " data here needs " + std::to_string(need) +
                           " (" + std::to_string(counts.of(p.decl.cls)) + " x " +
                           std::to_string(in.components) + ")");
    in.data = p.nums;
    if (p.decl.array_len == 1 &&
        (p.decl.type == ParamType::Point || p.decl.type == ParamType::Vector ||
         p.decl.type == ParamType::Normal)) {
      for (size_t i = 0; i + 2 < in.data.size(); i += 3) {
        DVec3 v(in.data[i], in.data[i + 1], in.data[i + 2]);
        if (p.decl.type == ParamType::Point)
          v = transform_point(camera_from_object, v);
        else if (p.decl.type == ParamType::Vector)
          v = transform_vector(camera_from_object, v);
        else
          v = transform_normal(object_from_camera, v);
        in.data[i] = v.x, in.data[i + 1] = v.y, in.data[i + 2] = v.z;
      }
    }
    out.push_back(std::move(in));
  }
  return out;
}

std::vector<DVec3> collect_positions(const ParamList& params, const Mat4& camera_from_object,
                                     const SourceLoc& loc, const std::string& request) {
  std::vector<DVec3> pts;
  if (const Param* p = params.find("P")) {
    if (p->nums.size() % 3 != 0)
      throw SceneError(
          loc, request,
          "\"P\" has " + std::to_string(p->nums.size()) + " values, not a multiple of 3");
    for (size_t i = 0; i < p->nums.size(); i += 3)
      pts.push_back(
          transform_point(camera_from_object, DVec3(p->nums[i], p->nums[i + 1], p->nums[i + 2])));
    return pts;
  }
  if (const Param* p = params.find("Pw")) {
    if (p->nums.size() % 4 != 0)
      throw SceneError(
          loc, request,
          "\"Pw\" has " + std::to_string(p->nums.size()) + " values, not a multiple of 4");
    for (size_t i = 0; i < p->nums.size(); i += 4) {
      double w = p->nums[i + 3];
      if (w == 0.0) w = 1.0;
      pts.push_back(transform_point(camera_from_object,
                                    DVec3(p->nums[i], p->nums[i + 1], p->nums[i + 2]) / w));
    }
    return pts;
  }
  throw SceneError(loc, request, "no \"P\" or \"Pw\" positions given");
}

ShapeVar pick_var(const PrimVarInput& in, const CornerIndices& idx) {
  ShapeVar v;
  v.name = in.name;
  v.type = in.decl.type;
  v.components = in.components;
  const int c = in.components;
  auto copy_item = [&](size_t item) {
    for (int m = 0; m < c; ++m) v.data.push_back(static_cast<float>(in.data[item * c + m]));
  };
  switch (in.decl.cls) {
    case StorageClass::Constant:
      v.interp = VarInterp::Constant;
      copy_item(0);
      break;
    case StorageClass::Uniform:
      v.interp = VarInterp::Constant;
      copy_item(idx.uniform);
      break;
    case StorageClass::Varying:
      v.interp = VarInterp::Bilinear;
      for (size_t k : idx.varying) copy_item(k);
      break;
    case StorageClass::Vertex:
      v.interp = VarInterp::Bilinear;
      for (size_t k : idx.vertex) copy_item(k);
      break;
    case StorageClass::FaceVarying:
      v.interp = VarInterp::Bilinear;
      for (size_t k : idx.facevarying) copy_item(k);
      break;
  }
  return v;
}

}  // namespace reyes
