// A remote_robot client as its own process, for the killed-client test: starts the robot and commands
// 20 mm/s along x every 10 ms until it is killed. Usage: test_remote_client_helper ENDPOINT
#include <remote_robot.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s ENDPOINT\n", argv[0]);
    return 2;
  }
  humanpt::remote::RemoteParams p;
  p.endpoint = argv[1];
  humanpt::remote::RemoteRobot robot(p);
  if (robot.start() != humanpt::RobotStatus::Ok) return 1;
  humanpt::FlangeTwist fV;
  fV.v_mm_s = humanpt::Vec3(20, 0, 0);
  for (;;) {
    humanpt::RobotState s;
    robot.read(s);
    robot.command(fV);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}
