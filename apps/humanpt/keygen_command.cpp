// humanpt keygen: a CURVE key pair for robot-server or a remote_robot client (docs/remote.md).
#include "commands.hpp"

#include <humanpt/remote/curve_keys.hpp>

#include <humanpt/errors.hpp>

#include <iostream>
#include <memory>

namespace humanpt::cli {

void add_keygen_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::string out, name = "humanpt";
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("keygen", "Write a ZeroMQ CURVE key pair: DIR/NAME.key (secret) and DIR/NAME.pub");
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_option("--name", o->name, "file name stem (default: humanpt)");
  cmd->callback([o, &exit_code] {
    if (!remote::curve_available()) throw InputError("keygen: this libzmq has no CURVE support (zmq_has(\"curve\"))");
    const auto keys = remote::generate_keypair();
    remote::write_keypair(keys, o->out, o->name);
    std::cout << "secret key: " << o->out << "/" << o->name << ".key (mode 0600)\n"
              << "public key: " << o->out << "/" << o->name << ".pub  " << keys.public_z85 << "\n";
    exit_code = 0;
  });
}

}  // namespace humanpt::cli
