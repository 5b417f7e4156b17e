#pragma once
// The wire schema between remote_robot (client) and `humanpt robot-server`. Binary, little-endian,
// documented in docs/remote.md. decode() never throws and never reads past its input: every failure
// comes back as a DecodeError with a message saying what was expected.
// Public API of remote_robot: used by the host's robot server and the fuzzers.
#include <humanpt/interfaces.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace humanpt::remote {

/// Bumped on any change of the layout below; a peer with another version is refused.
constexpr std::uint16_t kSchemaVersion = 2;  ///< 2: the kinematics message
constexpr std::uint32_t kMagic = 0x52545048;      ///< "HPTR" as little-endian bytes
constexpr std::size_t kHeaderBytes = 16;          ///< magic u32, version u16, type u8, kind u8, seq u32, len u32
constexpr std::size_t kMaxPayloadBytes = 2048;    ///< longest valid payload is well below this
constexpr std::size_t kMaxErrorChars = 1024;
constexpr std::size_t kMaxJoints = 16;

enum class MsgType : std::uint8_t { Start = 1, Read = 2, Command = 3, Stop = 4, PlaceFlange = 5, Kinematics = 6 };
constexpr std::uint8_t kLastMsgType = 6;

/// What a kinematics request asks of the served robot's ArmKinematics (interfaces.hpp).
enum class KinematicsOp : std::uint8_t {
  Info = 1,            ///< does the served robot offer kinematics, and how many joints
  Forward = 2,         ///< ^W T_F at q
  Inverse = 3,         ///< q reaching ^W T_F from the seed q
  LimitMargin = 4,     ///< smallest joint distance to a limit at q, rad
  Manipulability = 5,  ///< manipulability at q
};
enum class MsgKind : std::uint8_t { Request = 0, Reply = 1 };

/// Request payloads: Command carries a twist, PlaceFlange a pose, Kinematics its op, joints and (Inverse)
/// a pose; the others are empty.
struct Request {
  MsgType type = MsgType::Read;
  std::uint32_t seq = 0;
  FlangeTwist twist;           ///< Command: mm/s, rad/s in F
  Pose wTf = Pose::Identity(); ///< PlaceFlange, Kinematics Inverse: ^W T_F, mm
  KinematicsOp kin_op = KinematicsOp::Info;  ///< Kinematics
  std::vector<double> q_rad;   ///< Kinematics: the joints (Inverse: the seed), at most kMaxJoints
};

/// Reply payloads: status and error for all; the rest depends on the type.
struct Reply {
  MsgType type = MsgType::Read;
  std::uint32_t seq = 0;
  RobotStatus status = RobotStatus::Ok;
  std::string error;           ///< the served robot's last_error() or the server's reason
  double period_s = 0;         ///< Start
  bool simulated = false;      ///< Start: the served robot has the SimulatedRobot capability
  RobotState state;            ///< Read
  bool placed = false;         ///< PlaceFlange
  KinematicsOp kin_op = KinematicsOp::Info;  ///< Kinematics: the op answered
  bool has_kinematics = false; ///< Kinematics Info: the served robot offers ArmKinematics
  int joint_count = 0;         ///< Kinematics Info
  bool reached = false;        ///< Kinematics Inverse: a solution within the limits was found (in q_rad)
  Pose kin_wTf = Pose::Identity();  ///< Kinematics Forward
  std::vector<double> q_rad;   ///< Kinematics Inverse
  double value = 0;            ///< Kinematics LimitMargin (rad), Manipulability
};

enum class DecodeError {
  None, Truncated, BadMagic, WrongVersion, WrongKind, UnknownType, BadLength, BadValue
};
const char* to_string(DecodeError e);

template <class T>
struct Decoded {
  std::optional<T> value;
  DecodeError error = DecodeError::None;
  std::string message;  ///< what was expected and what was found
};

std::vector<std::uint8_t> encode(const Request& r);
std::vector<std::uint8_t> encode(const Reply& r);
Decoded<Request> decode_request(const std::uint8_t* data, std::size_t size);
Decoded<Reply> decode_reply(const std::uint8_t* data, std::size_t size);
const char* to_string(MsgType t);

}  // namespace humanpt::remote
