#include <humanpt/plugin_loader.hpp>

#include <humanpt/errors.hpp>

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace humanpt {
namespace {

std::string executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::vector<std::string> split_colon(const char* s) {
  std::vector<std::string> out;
  if (!s) return out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ':'))
    if (!item.empty()) out.push_back(item);
  return out;
}

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw PluginError("plugin " + path + ": " + why);
}

// Runs a factory. Whatever it throws is re-created here, in the host, with the same type (for the
// project's own error classes) and the component named: the host never depends on an exception object
// whose code lives in the plugin.
void* create_guarded(const ComponentDescriptor& c, const ComponentContext& ctx, const std::string& path) {
  const std::string who = std::string(c.name) + " (" + path + ")";
  try {
    return c.create(ctx);
  } catch (const ConfigError& e) {
    throw ConfigError(e.what());
  } catch (const InputError& e) {
    throw InputError(e.what());
  } catch (const PluginError& e) {
    throw PluginError(e.what());
  } catch (const std::exception& e) {
    throw PluginError("component " + who + ": " + e.what());
  } catch (...) {
    throw PluginError("component " + who + ": unknown exception");
  }
}

// ---- the ELF check before dlopen ----
// dlopen maps the file's segments; one that lies past the end of a truncated file faults with SIGBUS
// when touched, which kills the host. So the headers are read with plain reads first: the ELF magic,
// class, byte order, type and machine of this process, and every header table and loadable segment
// inside the file.

// Reads exactly `n` bytes at `offset`; false at end of file or on error.
bool read_at(int fd, void* buf, std::size_t n, off_t offset) {
  auto* p = static_cast<char*>(buf);
  while (n > 0) {
    const ssize_t r = ::pread(fd, p, n, offset);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
    offset += r;
  }
  return true;
}

// The machine this process runs as (from its own executable), 0 if unknown.
Elf64_Half host_machine() {
  const int fd = ::open("/proc/self/exe", O_RDONLY | O_CLOEXEC);
  Elf64_Ehdr eh{};
  const bool ok = fd >= 0 && read_at(fd, &eh, sizeof eh, 0);
  if (fd >= 0) ::close(fd);
  return ok && std::memcmp(eh.e_ident, ELFMAG, SELFMAG) == 0 ? eh.e_machine : 0;
}

/// @throws PluginError "plugin <path>: not a loadable shared library: <reason>" for a file that dlopen
/// could not map safely: not ELF, another class, byte order or machine, not a shared object, or a header
/// table or segment beyond the end of the file (truncated).
void check_elf_file(const std::string& path) {
  const std::string prefix = "not a loadable shared library: ";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) refuse(path, "cannot open: " + std::string(std::strerror(errno)));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st{};
  if (::fstat(fd, &st) != 0) refuse(path, "cannot stat: " + std::string(std::strerror(errno)));
  if (!S_ISREG(st.st_mode)) refuse(path, prefix + "not a regular file");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  Elf64_Ehdr eh{};
  if (size < EI_NIDENT || !read_at(fd, eh.e_ident, EI_NIDENT, 0) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0)
    refuse(path, prefix + "not an ELF file (no ELF magic in its first bytes)");
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || sizeof(void*) != 8)
    refuse(path, prefix + "not a 64-bit ELF file (EI_CLASS " + std::to_string(eh.e_ident[EI_CLASS]) + ")");
  const unsigned char host_data = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ ? ELFDATA2LSB : ELFDATA2MSB;
  if (eh.e_ident[EI_DATA] != host_data) refuse(path, prefix + "ELF file of the other byte order");
  if (size < sizeof eh || !read_at(fd, &eh, sizeof eh, 0))
    refuse(path, prefix + "truncated: the file (" + std::to_string(size) + " bytes) ends inside the ELF header");
  if (eh.e_type != ET_DYN) refuse(path, prefix + "ELF file is not a shared object (e_type " + std::to_string(eh.e_type) + ")");
  const Elf64_Half machine = host_machine();
  if (machine != 0 && eh.e_machine != machine)
    refuse(path, prefix + "built for another machine (e_machine " + std::to_string(eh.e_machine) + ", this host " +
                     std::to_string(machine) + ")");
  auto table_inside = [&](const char* what, std::uint64_t off, std::uint64_t count, std::uint64_t entry,
                          std::uint64_t expected_entry) {
    if (count == 0) return;
    if (entry != expected_entry)
      refuse(path, prefix + what + " entry size " + std::to_string(entry) + ", expected " + std::to_string(expected_entry));
    const std::uint64_t end = off + count * entry;  // no overflow: count, entry < 2^16
    if (off > size || end > size)
      refuse(path, prefix + "truncated: its " + what + " ends at byte " + std::to_string(end) + ", the file has " +
                       std::to_string(size) + " bytes");
  };
  if (eh.e_phnum == 0) refuse(path, prefix + "ELF file without program headers");
  table_inside("program header table", eh.e_phoff, eh.e_phnum, eh.e_phentsize, sizeof(Elf64_Phdr));
  table_inside("section header table", eh.e_shoff, eh.e_shnum, eh.e_shentsize, sizeof(Elf64_Shdr));
  for (Elf64_Half i = 0; i < eh.e_phnum; ++i) {
    Elf64_Phdr ph{};
    if (!read_at(fd, &ph, sizeof ph, static_cast<off_t>(eh.e_phoff + std::uint64_t(i) * sizeof ph)))
      refuse(path, prefix + "cannot read program header " + std::to_string(i));
    if (ph.p_type != PT_LOAD && ph.p_type != PT_DYNAMIC) continue;
    if (ph.p_offset > size || ph.p_filesz > size - ph.p_offset)
      refuse(path, prefix + "truncated: its " + (ph.p_type == PT_LOAD ? "loadable segment" : "dynamic section") +
                       " (program header " + std::to_string(i) + ") ends at byte " +
                       std::to_string(ph.p_offset + ph.p_filesz) + ", the file has " + std::to_string(size) + " bytes");
  }
}

}  // namespace

std::string PluginLoader::file_name(const std::string& name) { return "humanpt_" + name + ".so"; }

PluginLoader::PluginLoader(std::vector<std::string> dirs) : dirs_(std::move(dirs)) {
  for (auto& d : split_colon(std::getenv("HUMANPT_PLUGIN_PATH"))) dirs_.push_back(d);
  const std::string exe = executable_dir();
  if (!exe.empty()) {
    dirs_.push_back((fs::path(exe) / ".." / "plugins").lexically_normal().string());
    dirs_.push_back((fs::path(exe) / ".." / "lib" / "humanpt" / "plugins").lexically_normal().string());
  }
}

std::shared_ptr<const LoadedPlugin> PluginLoader::load(const std::string& name) const {
  std::string path;
  const bool is_path = name.find('/') != std::string::npos || fs::path(name).extension() == ".so";
  if (is_path) {
    path = name;
    if (!fs::exists(path)) refuse(path, "file not found");
  } else {
    for (const auto& d : dirs_) {
      const fs::path candidate = fs::path(d) / file_name(name);
      if (fs::exists(candidate)) {
        path = candidate.string();
        break;
      }
    }
    if (path.empty()) {
      std::string searched;
      for (const auto& d : dirs_) searched += "\n  " + d;
      throw PluginError("plugin \"" + name + "\": no file " + file_name(name) + " in the search path:" +
                        (searched.empty() ? std::string(" (empty)") : searched) +
                        "\n(add folders with plugins.search_path in the config or HUMANPT_PLUGIN_PATH)");
    }
  }

  check_elf_file(path);  // before dlopen: a truncated file would fault (SIGBUS) inside it
  dlerror();
  // RTLD_NODELETE: a plugin's code stays mapped until the process exits, even after its last handle is
  // closed. Objects that outlive their component (an exception in flight, a static destructor, a vtable
  // pointer in a log message) can then never jump into unmapped memory; and leak reports can name it.
  void* raw = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!raw) {
    const char* err = dlerror();
    refuse(path, std::string("not a loadable shared library: ") + (err ? err : "unknown dlopen error"));
  }
  std::shared_ptr<void> handle(raw, [](void* h) { dlclose(h); });

  dlerror();
  void* sym = dlsym(raw, HUMANPT_PLUGIN_ENTRY_NAME);
  if (!sym) refuse(path, "no entry point " HUMANPT_PLUGIN_ENTRY_NAME " (not a HumanPT plugin)");
  using Entry = const PluginDescriptor* (*)();
  const PluginDescriptor* d = reinterpret_cast<Entry>(sym)();
  if (!d) refuse(path, "entry point returned no descriptor");
  if (d->api_version != kPluginApiVersion)
    refuse(path, "built for plugin API version " + std::to_string(d->api_version) + ", this host needs " +
                     std::to_string(kPluginApiVersion) + " (rebuild the plugin)");
  if (d->descriptor_size != sizeof(PluginDescriptor))
    refuse(path, "descriptor size " + std::to_string(d->descriptor_size) + " bytes, expected " +
                     std::to_string(sizeof(PluginDescriptor)) + " (built against other headers)");
  if (d->component_size != sizeof(ComponentDescriptor))
    refuse(path, "component descriptor size " + std::to_string(d->component_size) + " bytes, expected " +
                     std::to_string(sizeof(ComponentDescriptor)));
  if (!d->name || !*d->name) refuse(path, "descriptor has no plugin name");
  if (d->component_count == 0 || !d->components) refuse(path, "descriptor lists no components");

  auto plugin = std::make_shared<LoadedPlugin>();
  plugin->handle_ = handle;
  plugin->descriptor_ = d;
  plugin->path_ = path;
  plugin->name_ = d->name;
  for (std::uint32_t i = 0; i < d->component_count; ++i) {
    const ComponentDescriptor& c = d->components[i];
    if (!c.name || !c.create) refuse(path, "component " + std::to_string(i) + " has no name or factory");
    const auto r = static_cast<std::uint32_t>(c.role);
    if (r < 1 || r > 4) refuse(path, std::string("component ") + c.name + " has unknown role " + std::to_string(r));
    plugin->components_.push_back({c.name, c.role});
  }
  return plugin;
}

void* LoadedPlugin::create(const std::string& component, Role role, const ComponentContext& ctx) const {
  std::string available;
  for (std::uint32_t i = 0; i < descriptor_->component_count; ++i) {
    const ComponentDescriptor& c = descriptor_->components[i];
    if (c.role == role && component == c.name) {
      void* obj = create_guarded(c, ctx, path_);
      if (!obj) throw PluginError("plugin " + path_ + ": component " + component + " returned nothing");
      return obj;
    }
    if (c.role == role) available += std::string(available.empty() ? "" : ", ") + c.name;
  }
  throw PluginError("plugin " + path_ + " (" + name_ + ") has no " + to_string(role) + " component \"" +
                    component + "\"" + (available.empty() ? " (it has none of that role)" : "; it has: " + available));
}

namespace {
template <class T>
Owned<T> own(void* obj, std::shared_ptr<void> handle) {
  // The deleter holds the library handle so that the code of T's destructor stays mapped.
  return Owned<T>(static_cast<T*>(obj), [handle](T* p) { delete p; });
}
}  // namespace

Owned<ImageSource> LoadedPlugin::create_image_source(const std::string& c, const ComponentContext& ctx) const {
  return own<ImageSource>(create(c, Role::ImageSource, ctx), handle_);
}
Owned<FeatureDetector> LoadedPlugin::create_detector(const std::string& c, const ComponentContext& ctx) const {
  return own<FeatureDetector>(create(c, Role::FeatureDetector, ctx), handle_);
}
Owned<PoseEstimator> LoadedPlugin::create_pose_estimator(const std::string& c, const ComponentContext& ctx) const {
  return own<PoseEstimator>(create(c, Role::PoseEstimator, ctx), handle_);
}
Owned<RobotInterface> LoadedPlugin::create_robot(const std::string& c, const ComponentContext& ctx) const {
  return own<RobotInterface>(create(c, Role::Robot, ctx), handle_);
}

}  // namespace humanpt
