#include "app/output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace vibrocoat::app {

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec)
      throw std::runtime_error(fmt::format("cannot create directory {}: {}",
                                           path.parent_path().string(), ec.message()));
  }
  const std::filesystem::path tmp =
      path.parent_path() / fmt::format(".{}.tmp{}", path.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error(
          fmt::format("cannot write {}: {}", path.string(), std::strerror(errno)));
    out << content;
    out.flush();
    if (!out) {
      const int err = errno;  // ENOSPC on a full disk
      out.close();
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(
          fmt::format("cannot write {}: {}", path.string(), std::strerror(err)));
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(fmt::format("cannot write {}: {}", path.string(), why));
  }
}

namespace {

using ojson = nlohmann::ordered_json;

ojson number_value(double x) {
  if (std::isnan(x)) return nullptr;
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

std::string dump(const ojson& j, int indent) {
  return j.dump(indent > 0 ? indent : -1, ' ', false, ojson::error_handler_t::replace);
}

}  // namespace

std::string json_escape(const std::string& s) { return dump(ojson(s), 0); }

std::string json_number(double x) { return dump(number_value(x), 0); }

JsonObject& JsonObject::add(const std::string& key, double value) {
  json_[key] = number_value(value);
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, long value) {
  json_[key] = value;
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, bool value) {
  json_[key] = value;
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::string& value) {
  json_[key] = value;
  return *this;
}
JsonObject& JsonObject::add_json(const std::string& key, const ojson& value) {
  json_[key] = value;
  return *this;
}
JsonObject& JsonObject::add_raw(const std::string& key, const std::string& json) {
  try {
    json_[key] = ojson::parse(json);
  } catch (const ojson::parse_error& e) {
    throw std::invalid_argument("JsonObject::add_raw: '" + key + "' is not JSON: " + e.what());
  }
  return *this;
}

std::string JsonObject::str(int indent) const {
  if (indent > 0) return dump(json_, indent);
  // One line, keeping the `"key": value` spacing of the multi-line form (readers grep for it).
  std::string out = "{";
  for (const auto& [key, value] : json_.items())
    out += (out.size() > 1 ? ", " : "") + json_escape(key) + ": " + dump(value, 0);
  return out + "}";
}

bool run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  const char* env = std::getenv("VIBROCOAT_SCRIPTS");
  const std::string dir = env ? env : VIBROCOAT_SCRIPTS_DIR;
  // Debian's interpreter, where python3-matplotlib lives (a PATH python3 may be another one).
  const char* py_env = std::getenv("VIBROCOAT_PYTHON");
  const std::string python = py_env                                             ? py_env
                             : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                                            : "python3";
  // The scripts take positional paths: "./" keeps a relative path with a leading dash a path.
  std::vector<std::string> argv_text{python, dir + "/" + script};
  for (const auto& a : args) argv_text.push_back(!a.empty() && a[0] == '-' ? "./" + a : a);
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawn = ::posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  bool ok = spawn == 0;
  if (ok) {
    while (::waitpid(pid, &status, 0) < 0)
      if (errno != EINTR) {
        ok = false;
        break;
      }
    ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  if (!ok) {
    std::cerr << "vibrocoat: warning: plot " << script << " failed (is python3-matplotlib "
                 "installed? run scripts/setup.sh)\n";
    return false;
  }
  return true;
}

}  // namespace vibrocoat::app
