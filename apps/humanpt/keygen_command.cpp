// humanpt keygen: a CURVE key pair for robot-server or a remote_robot client (docs/remote.md).
#include "commands.hpp"

#include <humanpt/log.hpp>
#include <humanpt/remote/curve_keys.hpp>

#include <humanpt/errors.hpp>

#include <filesystem>
#include <iostream>
#include <memory>

namespace humanpt::cli {

void add_keygen_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::string out, name = "humanpt";
    bool force = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("keygen", "Write a ZeroMQ CURVE key pair: DIR/NAME.key (secret) and DIR/NAME.pub");
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_option("--name", o->name, "file name stem")->capture_default_str();
  cmd->add_flag("--force", o->force, "replace an existing key pair (a server or client using it must get the new keys)");
  cmd->callback([o, &exit_code] {
    if (!remote::curve_available()) throw InputError("keygen: this libzmq has no CURVE support (zmq_has(\"curve\"))");
    const std::filesystem::path secret = std::filesystem::path(o->out) / (o->name + ".key");
    const std::filesystem::path pub = std::filesystem::path(o->out) / (o->name + ".pub");
    for (const auto& f : {secret, pub})
      if (std::filesystem::exists(f) && !o->force) {
        logging::error("humanpt keygen: " + f.string() + " exists: refusing to replace a key pair in use "
                       "(--force replaces it, or choose another --name or --out)");
        exit_code = 4;
        return;
      }
    const auto keys = remote::generate_keypair();
    remote::write_keypair(keys, o->out, o->name);
    std::cout << "secret key: " << secret.string() << " (mode 0600)\n"
              << "public key: " << pub.string() << "  " << keys.public_z85 << "\n";
    exit_code = 0;
  });
}

}  // namespace humanpt::cli
