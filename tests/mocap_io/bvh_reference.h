// An independent BVH evaluator for the tests: its own whitespace tokenizer and hierarchy parse,
// and transforms composed with Eigen::AngleAxisd per rotation channel; it shares no code with
// mocap_io's reader or kinematics.
#pragma once

#include <Eigen/Geometry>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace boneless::mocap::reference {

struct Joint {
  std::string name;
  int parent = -1;
  bool end = false;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<std::string> channels;
};

struct Clip {
  std::vector<Joint> joints;
  std::vector<std::vector<double>> rows;
  double frame_time = 0;
};

inline Clip parse(const std::string& text) {
  Clip c;
  std::istringstream in(text);
  std::string tok;
  std::vector<int> stack;
  int last = -1;
  while (in >> tok) {
    if (tok == "ROOT" || tok == "JOINT") {
      Joint j;
      std::getline(in, j.name);
      while (!j.name.empty() && (j.name.back() == '\r' || j.name.back() == ' ' || j.name.back() == '\t')) j.name.pop_back();
      while (!j.name.empty() && (j.name.front() == ' ' || j.name.front() == '\t')) j.name.erase(0, 1);
      bool opens = !j.name.empty() && j.name.back() == '{';
      if (opens) j.name.pop_back();
      while (!j.name.empty() && (j.name.back() == ' ' || j.name.back() == '\t')) j.name.pop_back();
      j.parent = stack.empty() ? -1 : stack.back();
      c.joints.push_back(j);
      last = static_cast<int>(c.joints.size()) - 1;
      if (opens) stack.push_back(last);
    } else if (tok == "End") {
      in >> tok;  // Site
      Joint j;
      j.end = true;
      j.parent = stack.back();
      c.joints.push_back(j);
      last = static_cast<int>(c.joints.size()) - 1;
    } else if (tok == "{") {
      stack.push_back(last);
    } else if (tok == "}") {
      stack.pop_back();
    } else if (tok == "OFFSET") {
      auto& o = c.joints[static_cast<std::size_t>(stack.back())].offset;
      in >> o.x() >> o.y() >> o.z();
    } else if (tok == "CHANNELS") {
      int n;
      in >> n;
      for (int i = 0; i < n; ++i) {
        in >> tok;
        c.joints[static_cast<std::size_t>(stack.back())].channels.push_back(tok);
      }
    } else if (tok == "MOTION") {
      break;
    }
  }
  std::size_t count = 0;
  for (const auto& j : c.joints) count += j.channels.size();
  in >> tok;           // Frames:
  long frames;
  in >> frames;
  in >> tok >> tok;    // Frame Time:
  in >> c.frame_time;
  std::vector<double> row;
  double v;
  while (in >> v) {
    row.push_back(v);
    if (row.size() == count) {
      c.rows.push_back(row);
      row.clear();
    }
  }
  return c;
}

inline Clip parse_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return parse(ss.str());
}

// World positions of every joint (End Sites included) for row `frame`.
inline std::vector<Eigen::Vector3d> world_positions(const Clip& c, std::size_t frame) {
  std::vector<Eigen::Affine3d> world(c.joints.size());
  std::vector<Eigen::Vector3d> out(c.joints.size());
  std::size_t at = 0;
  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    const Joint& jt = c.joints[j];
    Eigen::Vector3d t = jt.offset;
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (const auto& ch : jt.channels) {
      const double v = c.rows[frame][at++];
      const int axis = ch[0] == 'X' ? 0 : ch[0] == 'Y' ? 1 : 2;
      if (ch.find("position") != std::string::npos) t[axis] += v;
      else q = q * Eigen::Quaterniond(Eigen::AngleAxisd(v * M_PI / 180.0, Eigen::Vector3d::Unit(axis)));
    }
    const Eigen::Affine3d local = Eigen::Translation3d(t) * q;
    world[j] = jt.parent < 0 ? local : world[static_cast<std::size_t>(jt.parent)] * local;
    out[j] = world[j].translation();
  }
  return out;
}

}  // namespace boneless::mocap::reference
