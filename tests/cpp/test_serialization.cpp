// The binary model format (robodyn/serialization.hpp): random trees and a URDF model with
// frames, a coordinate map, motors and static and LuGre friction come back bit for bit, every
// field and every algorithm's result; every truncation, trailing bytes, another magic, an
// unknown version and a count larger than the bytes are refused with ModelError; save_model and
// load_model through a file, and the file errors.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "check.hpp"
#include "models.hpp"

namespace {

using namespace robodyn_test;
namespace fs = std::filesystem;

// ---- bit-for-bit equality ----

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <typename A, typename B>
bool same_bits(const Eigen::DenseBase<A>& a, const Eigen::DenseBase<B>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      if (!same_bits(a(i, j), b(i, j))) return false;
  return true;
}

bool same_limits(const JointLimits& a, const JointLimits& b) {
  return same_bits(a.lower, b.lower) && same_bits(a.upper, b.upper) && same_bits(a.velocity, b.velocity) &&
         same_bits(a.effort, b.effort);
}

bool same_friction(const JointFriction& a, const JointFriction& b) {
  return a.kind == b.kind && same_bits(a.viscous, b.viscous) && same_bits(a.coulomb_pos, b.coulomb_pos) &&
         same_bits(a.coulomb_neg, b.coulomb_neg) && same_bits(a.breakaway, b.breakaway) &&
         same_bits(a.stribeck_velocity, b.stribeck_velocity) && same_bits(a.stribeck_exponent, b.stribeck_exponent) &&
         same_bits(a.smoothing, b.smoothing) && same_bits(a.sigma0, b.sigma0) && same_bits(a.sigma1, b.sigma1);
}

// Every field of `copy` is that of `model`, bit for bit: the stored ones and the derived ones
void check_same_fields(const Model& model, const Model& copy) {
  CHECK(copy.name == model.name && same_bits(copy.gravity, model.gravity));
  CHECK(copy.parent == model.parent && copy.joint_type == model.joint_type);
  CHECK(copy.body_names == model.body_names && copy.joint_names == model.joint_names);
  CHECK(copy.nbodies() == model.nbodies());
  for (int i = 0; i < std::min(copy.nbodies(), model.nbodies()); ++i) {
    CHECK(same_bits(copy.X_tree[i].E, model.X_tree[i].E) && same_bits(copy.X_tree[i].r, model.X_tree[i].r));
    CHECK(same_bits(copy.I[i].m, model.I[i].m) && same_bits(copy.I[i].h, model.I[i].h) &&
          same_bits(copy.I[i].I, model.I[i].I));
    CHECK(same_bits(copy.user_frame[i].R, model.user_frame[i].R) &&
          same_bits(copy.user_frame[i].p, model.user_frame[i].p));
    CHECK(same_bits(copy.joint_axis[i], model.joint_axis[i]) && same_limits(copy.limits[i], model.limits[i]));
  }
  CHECK(copy.frames.size() == model.frames.size() && copy.end_effector == model.end_effector);
  for (std::size_t k = 0; k < std::min(copy.frames.size(), model.frames.size()); ++k) {
    const Frame &a = copy.frames[k], &b = model.frames[k];
    CHECK(a.name == b.name && a.body == b.body && same_bits(a.placement.R, b.placement.R) &&
          same_bits(a.placement.p, b.placement.p));
  }
  CHECK(same_bits(copy.T, model.T) && same_bits(copy.q0, model.q0));
  CHECK(copy.coordinate_names == model.coordinate_names);
  CHECK(copy.coordinate_limits.size() == model.coordinate_limits.size());
  for (std::size_t j = 0; j < std::min(copy.coordinate_limits.size(), model.coordinate_limits.size()); ++j)
    CHECK(same_limits(copy.coordinate_limits[j], model.coordinate_limits[j]));
  CHECK(same_bits(copy.rotor_inertia, model.rotor_inertia) && same_bits(copy.Gamma, model.Gamma) &&
        same_bits(copy.B_m, model.B_m));
  CHECK(copy.friction.size() == model.friction.size());
  for (std::size_t j = 0; j < std::min(copy.friction.size(), model.friction.size()); ++j)
    CHECK(same_friction(copy.friction[j], model.friction[j]));
}

// The algorithms give the same bits on both models: dynamics, the LuGre terms and every frame
void check_same_results(const Model& model, const Model& copy, unsigned seed) {
  Rng rng(seed);
  const int N = model.dof();
  const VectorXd q = random_vector(rng, N), qd = random_vector(rng, N), qdd = random_vector(rng, N),
                 z = random_vector(rng, N, 1e-5);
  Data a(model), b(copy);
  CHECK(same_bits(rnea(copy, b, q, qd, qdd), rnea(model, a, q, qd, qdd)));
  CHECK(same_bits(crba(copy, b, q), crba(model, a, q)));
  CHECK(same_bits(forward_dynamics(copy, b, q, qd, qdd), forward_dynamics(model, a, q, qd, qdd)));
  CHECK(same_bits(lugre_friction(copy, b, qd, z), lugre_friction(model, a, qd, z)));
  CHECK(kinetic_energy(copy, b, q, qd) == kinetic_energy(model, a, q, qd));
  for (int frame = 0; frame < static_cast<int>(model.frames.size()); ++frame)
    CHECK(same_bits(jacobian(copy, b, q, frame), jacobian(model, a, q, frame)));
}

// serialize, deserialize: the same model, whose bytes are the same
void check_round_trip(const Model& model, unsigned seed) {
  const std::string bytes = serialize(model);
  const Model copy = deserialize(bytes);
  check_same_fields(model, copy);
  check_same_results(model, copy, seed);
  CHECK(serialize(copy) == bytes);
}

// ---- the models ----

JointFriction lugre_friction_law() {
  JointFriction f;
  f.kind = JointFriction::Kind::LuGre;
  f.viscous = 0.4;
  f.coulomb_pos = f.coulomb_neg = 1.0;
  f.breakaway = 1.5;
  f.stribeck_velocity = 1e-3;
  f.sigma0 = 1e5;
  f.sigma1 = 316.0;
  return f;
}

JointFriction static_friction_law() {
  JointFriction f;
  f.viscous = 0.3;
  f.coulomb_pos = 0.7;
  f.coulomb_neg = 0.4;
  f.breakaway = 1.2;
  f.stribeck_velocity = 0.01;
  f.stribeck_exponent = 1.5;
  f.smoothing = 1e-3;
  return f;
}

// The URDF tree of models.hpp (fixed links as frames, prismatic joints) with a frame of its own,
// a coordinate map onto 3 coordinates, coupled motors and static and LuGre friction
Model urdf_model_with_everything() {
  Model model = urdf::load_string(urdf_tree());
  Rng rng(3);
  model.add_frame("flange", "tool", random_placement(rng));
  model.end_effector = model.frame_id("arm_sensor");
  model.set_gravity(Vector3d(0.1, -0.2, -9.7));
  const int n = model.tree_dof(), N = 3;
  model.set_coordinate_map(random_matrix(rng, n, N), random_vector(rng, n, 0.1), {"a", "b", "c"},
                           {JointLimits{-1.0, 2.0, 3.0, 40.0}, JointLimits{}, JointLimits{-0.5, 0.5, 1.0, 9.0}});
  model.set_motors(Vector3d(1e-4, 2e-4, 3e-4), MatrixXd::Identity(N, N) * 50.0 + MatrixXd::Ones(N, N));
  model.set_friction(0, static_friction_law());
  model.set_friction(1, lugre_friction_law());
  model.set_friction(2, static_friction_law());
  return model;
}

void random_trees_round_trip() {
  unsigned seed = 0;
  for (int n : {1, 2, 5, 12, 30})
    for (bool branched : {false, true}) {
      Model model = random_tree(n, branched, ++seed);
      model.name = "tree " + std::to_string(seed);
      check_round_trip(model, seed);
    }
}

void urdf_model_round_trips() {
  const Model plain = urdf::load_string(urdf_tree());
  CHECK(plain.frames.size() > static_cast<std::size_t>(plain.nbodies()) + 1);  // fixed links as frames
  check_round_trip(plain, 1);
  const Model model = urdf_model_with_everything();
  CHECK(model.has_coordinate_map() && model.has_motors() && model.friction.size() == 3);
  check_round_trip(model, 2);
  // motors and friction without a coordinate map: the coordinate names and limits are the joints'
  Model tree = urdf::load_string(urdf_tree());
  const int N = tree.dof();
  tree.set_motors(VectorXd::Constant(N, 1e-4), 80.0 * MatrixXd::Identity(N, N));
  for (int i = 0; i < N; ++i) tree.set_friction(i, i % 2 ? lugre_friction_law() : static_friction_law());
  check_round_trip(tree, 3);
}

// ---- refusals ----

std::string with_version(std::string bytes, std::uint32_t version) {
  for (int k = 0; k < 4; ++k) bytes[8 + k] = static_cast<char>((version >> (8 * k)) & 0xffu);
  return bytes;
}

void header_is_magic_and_version() {
  const std::string bytes = serialize(planar_2r(Planar2R{0.5, 0.4, 2.0, 1.0, 0.25, 0.2, 0.05, 0.02, 9.81}));
  CHECK(bytes.substr(0, 8) == std::string("\x89robodyn", 8));
  CHECK(model_format_version == 2 && bytes.substr(8, 4) == std::string("\x02\x00\x00\x00", 4));
  CHECK_THROWS(deserialize(with_version(bytes, 1)), ModelError,
               "serialized model: header: format version 1 is unknown; this robodyn reads version 2");
  CHECK_THROWS(deserialize(with_version(bytes, 0)), ModelError, "format version 0 is unknown");
  CHECK_THROWS(deserialize(with_version(bytes, 0xffffffffu)), ModelError, "format version 4294967295 is unknown");
  for (std::size_t k = 0; k < 8; ++k) {
    std::string foreign = bytes;
    foreign[k] = static_cast<char>(foreign[k] ^ 0x20);
    CHECK_THROWS(deserialize(foreign), ModelError,
                 "serialized model: header: not a robodyn model (it does not start with the magic bytes \\x89robodyn)");
  }
  CHECK_THROWS(deserialize("<?xml version=\"1.0\"?>"), ModelError, "not a robodyn model");
  CHECK_THROWS(deserialize(""), ModelError, "header, magic at byte 0: truncated: needs 8 bytes, 0 remain");
}

// Each prefix is refused: by a read past its end, or a count or length its bytes cannot hold
void every_truncation_is_refused() {
  for (const Model& model : {urdf_model_with_everything(), random_tree(4, true, 9)}) {
    const std::string bytes = serialize(model);
    int refused = 0;
    for (std::size_t length = 0; length < bytes.size(); ++length) {
      try {
        deserialize(std::string_view(bytes).substr(0, length));
        robodyn_test::fail(__FILE__, __LINE__, "a prefix of " + std::to_string(length) + " bytes was accepted");
      } catch (const ModelError& e) {
        const std::string what = e.what();
        const bool says_why = what.find("truncated: needs") != std::string::npos ||
                              what.find("does not fit in the") != std::string::npos ||
                              what.find("exceeds the") != std::string::npos;
        if (!says_why) robodyn_test::fail(__FILE__, __LINE__, "prefix " + std::to_string(length) + ": " + what);
        refused += says_why;
      }
    }
    CHECK(refused == static_cast<int>(bytes.size()));
  }
}

void trailing_bytes_are_refused() {
  const std::string bytes = serialize(random_tree(3, false, 4));
  CHECK_THROWS(deserialize(bytes + '\0'), ModelError,
               "trailing data: 1 byte(s) after the end of the model at byte " + std::to_string(bytes.size()));
  CHECK_THROWS(deserialize(bytes + bytes), ModelError, "trailing data: " + std::to_string(bytes.size()) + " byte(s)");
}

// A body count of 2^62 in a short buffer is refused by the count check, before anything is
// allocated for it; so is a string length past the end
void huge_counts_and_lengths_are_refused() {
  const Model model = random_tree(2, false, 5);
  std::string bytes = serialize(model);
  const std::size_t count_at = 12 + 8 + model.name.size() + 3 * 8;
  CHECK(bytes[count_at] == 2);
  const std::uint64_t huge = std::uint64_t{1} << 62;
  for (int k = 0; k < 8; ++k) bytes[count_at + k] = static_cast<char>((huge >> (8 * k)) & 0xffu);
  CHECK_THROWS(deserialize(bytes), ModelError,
               "tree, body count at byte " + std::to_string(count_at) + ": the count " + std::to_string(huge) +
                   " does not fit in the " + std::to_string(bytes.size() - count_at - 8) + " bytes that remain");
  // a string length past the end: the model's name
  std::string name = serialize(model);
  name[12 + 7] = 0x7f;
  CHECK_THROWS(deserialize(name), ModelError, "model, name at byte 12: the length");
}

// ---- files ----

// A fresh directory of this test's own, removed at the end
struct TemporaryDirectory {
  fs::path path = fs::temp_directory_path() / ("robodyn_test_serialization_" + std::to_string(std::random_device{}()));
  TemporaryDirectory() { fs::create_directories(path); }
  ~TemporaryDirectory() { fs::remove_all(path); }
};

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

void files_round_trip_and_refuse() {
  const TemporaryDirectory dir;
  const Model model = urdf_model_with_everything();
  const std::string path = (dir.path / "arm.robodyn").string();
  save_model(model, path);
  const Model loaded = load_model(path);
  check_same_fields(model, loaded);
  CHECK(serialize(loaded) == serialize(model));
  save_model(random_tree(2, false, 1), path);  // replaced
  CHECK(load_model(path).nbodies() == 2);

  CHECK_THROWS(load_model((dir.path / "none.robodyn").string()), ModelError,
               "cannot read model file '" + (dir.path / "none.robodyn").string() + "': no such file");
  CHECK_THROWS(load_model(dir.path.string()), ModelError,
               "cannot read model file '" + dir.path.string() + "': not a regular file");
  CHECK_THROWS(save_model(model, dir.path.string()), ModelError,
               "cannot write model file '" + dir.path.string() + "'");
  CHECK_THROWS(save_model(model, (dir.path / "no" / "such" / "dir.robodyn").string()), ModelError,
               "cannot write model file");
  const fs::path urdf = dir.path / "arm.urdf";
  write_file(urdf, urdf_tree());
  CHECK_THROWS(load_model(urdf.string()), ModelError,
               "model file '" + urdf.string() + "': serialized model: header: not a robodyn model");
  const std::string bytes = serialize(model);
  write_file(dir.path / "short.robodyn", bytes.substr(0, bytes.size() / 2));
  CHECK_THROWS(load_model((dir.path / "short.robodyn").string()), ModelError,
               "model file '" + (dir.path / "short.robodyn").string() + "': serialized model: tree, body count");
  write_file(dir.path / "empty.robodyn", "");
  CHECK_THROWS(load_model((dir.path / "empty.robodyn").string()), ModelError, "magic at byte 0: truncated");
}

}  // namespace

int main() {
  RUN(random_trees_round_trip);
  RUN(urdf_model_round_trips);
  RUN(header_is_magic_and_version);
  RUN(every_truncation_is_refused);
  RUN(trailing_bytes_are_refused);
  RUN(huge_counts_and_lengths_are_refused);
  RUN(files_round_trip_and_refuse);
  return robodyn_test::exit_code();
}
