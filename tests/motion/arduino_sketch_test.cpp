#include "motion/arduino_sketch.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"

using namespace skinbot;
namespace fs = std::filesystem;

namespace {

const fs::path kArduinoAvr = "/usr/share/arduino/hardware/arduino/avr";
constexpr long kMegaFlash = 253952;  // boards.txt: mega atmega2560 upload.maximum_size
constexpr long kMegaRam = 8192;

/// A built-in robot, loaded once per test binary (loading reads its body mesh).
const design::RobotSpec& builtin(const std::string& name) {
  static std::map<std::string, design::RobotSpec> loaded;
  auto it = loaded.find(name);
  if (it == loaded.end())
    it = loaded.emplace(name, design::loadRobot(design::dataDir() / "robots" / name / "robot.toml"))
             .first;
  return it->second;
}

/// Every joint swings around 0 at `hz` within 60% of its limits, phases spread over the
/// joints, sampled at 5 ms for `seconds`.
motion::ServoProgram syntheticProgram(const design::RobotSpec& r, double seconds, double hz) {
  std::vector<double> t;
  std::vector<VecX> q;
  const int joints = static_cast<int>(r.links.size()) - 1;
  for (int i = 0; i * 0.005 <= seconds + 1e-9; ++i) {
    t.push_back(i * 0.005);
    VecX v(joints);
    for (int j = 0; j < joints; ++j) {
      const auto& l = r.links[static_cast<size_t>(j) + 1];
      const double amp = 0.6 * std::min(-l.lower_rad, l.upper_rad);
      v[j] = amp * std::sin(2 * std::numbers::pi * hz * t.back() + 0.7 * j);
    }
    q.push_back(v);
  }
  motion::ServoProgramOptions o;
  o.periodic = true;
  return motion::makeServoProgram(r, t, q, o);
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// Runs `cmd` with its output in `log`; returns the exit status.
int run(const std::string& cmd, const fs::path& log) {
  return std::system((cmd + " >" + log.string() + " 2>&1").c_str());
}

std::string tail(const fs::path& log, size_t chars = 3000) {
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  return s.size() > chars ? s.substr(s.size() - chars) : s;
}

/// The AVR toolchain, the Arduino core compiled once for the ATmega2560, and a Servo library.
struct AvrBuild {
  std::string problem;  ///< why nothing can be compiled; empty when ready
  fs::path dir;
  std::string flags;              ///< common avr-gcc flags and include directories
  std::vector<fs::path> objects;  ///< core and Servo library objects, link order
  std::string servo_library;      ///< which Servo library was used
  double setup_s = 0;
};

/// The Arduino Servo library's sources: the real one where installed, else skinbot's
/// stand-in of the same interface (Debian 12 does not package it; see arduino_servo/README.md).
std::pair<fs::path, std::vector<fs::path>> servoLibrary(std::string& which) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("SKINBOT_ARDUINO_SERVO_DIR")) candidates.emplace_back(env);
  candidates.emplace_back("/usr/share/arduino/libraries/Servo/src");
  if (const char* home = std::getenv("HOME"))
    candidates.push_back(fs::path(home) / "Arduino/libraries/Servo/src");
  for (const fs::path& c : candidates)
    if (fs::exists(c / "Servo.h") && fs::exists(c / "avr" / "Servo.cpp")) {
      which = "Arduino Servo library at " + c.string();
      return {c, {c / "avr" / "Servo.cpp"}};
    }
  const fs::path own = fs::path(SKINBOT_SOURCE_DIR) / "tests/motion/arduino_servo";
  which = "skinbot's Servo stand-in (" + own.string() + ")";
  return {own, {own / "Servo.cpp"}};
}

void compileCore(AvrBuild& b) {
  std::string missing;
  for (const char* tool : {"avr-gcc", "avr-g++", "avr-size", "avr-nm", "avr-objcopy"})
    if (std::system(("command -v " + std::string(tool) + " >/dev/null 2>&1").c_str()) != 0)
      missing += std::string(" ") + tool;
  const fs::path core = kArduinoAvr / "cores/arduino", variant = kArduinoAvr / "variants/mega";
  if (!fs::exists(core / "Arduino.h") || !fs::exists(variant / "pins_arduino.h"))
    missing += " the Arduino AVR core (" + core.string() + ")";
  if (!missing.empty()) {
    b.problem = "AVR tools missing:" + missing +
                "; run scripts/install_deps.sh (gcc-avr, avr-libc, binutils-avr, arduino-core-avr)";
    return;
  }
  const auto [servo_dir, servo_sources] = servoLibrary(b.servo_library);
  b.dir = fs::temp_directory_path() / ("skinbot_avr_" + std::to_string(::getpid()));
  fs::remove_all(b.dir);
  fs::create_directories(b.dir);
  // DECIMAL_DIG: Debian's avr-gcc 5.4 defines it for C only; the core's WString.cpp needs it.
  b.flags =
      "-mmcu=atmega2560 -DF_CPU=16000000L -DARDUINO=10819 -DARDUINO_AVR_MEGA2560 "
      "-DARDUINO_ARCH_AVR -Os -ffunction-sections -fdata-sections -I" +
      core.string() + " -I" + variant.string() + " -I" + servo_dir.string();
  const std::string cxx = "avr-g++ " + b.flags +
                          " -std=gnu++11 -fno-exceptions -fno-threadsafe-statics -fpermissive "
                          "-DDECIMAL_DIG=__DECIMAL_DIG__ -c ";
  std::vector<std::string> jobs;
  std::vector<fs::path> sources(servo_sources.begin(), servo_sources.end());
  for (const auto& e : fs::directory_iterator(core)) sources.push_back(e.path());
  for (const fs::path& src : sources) {
    const std::string ext = src.extension().string();
    const fs::path obj =
        b.dir / (std::to_string(b.objects.size()) + "_" + src.filename().string() + ".o");
    std::string cmd;
    if (ext == ".c")
      cmd = "avr-gcc " + b.flags + " -std=gnu11 -c ";
    else if (ext == ".cpp")
      cmd = cxx;
    else if (ext == ".S")
      cmd = "avr-gcc " + b.flags + " -x assembler-with-cpp -c ";
    else
      continue;
    jobs.push_back(cmd + src.string() + " -o " + obj.string());
    b.objects.push_back(obj);
  }
  // Two workers (the machine has two cores); each job logs to its own file.
  std::vector<int> rc(jobs.size(), -1);
  auto worker = [&](size_t first) {
    for (size_t i = first; i < jobs.size(); i += 2)
      rc[i] = run(jobs[i], b.dir / ("job" + std::to_string(i) + ".log"));
  };
  std::thread a(worker, 0), c(worker, 1);
  a.join();
  c.join();
  for (size_t i = 0; i < jobs.size(); ++i)
    if (rc[i] != 0) {
      b.problem = "compiling failed: " + jobs[i] + "\n" +
                  tail(b.dir / ("job" + std::to_string(i) + ".log"));
      return;
    }
}

/// What the linked sketch uses.
struct SketchImage {
  long flash = 0, ram = 0;  ///< text + data, data + bss (bytes)
  std::string nm;           ///< avr-nm -C -S output
  std::string flash_image;  ///< raw flash bytes from address 0
};

}  // namespace

class ArduinoSketchCompile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto t0 = std::chrono::steady_clock::now();
    build_ = new AvrBuild();
    compileCore(*build_);
    build_->setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "[ AVR      ] core + Servo compiled in " << build_->setup_s << " s, using "
              << build_->servo_library << "\n";
  }
  static void TearDownTestSuite() {
    if (!build_->dir.empty()) fs::remove_all(build_->dir);
    delete build_;
    build_ = nullptr;
  }

  /// Compiles `sketch` (as the Arduino IDE does: C++ with <Arduino.h> first), links it with
  /// the core and reads its size, symbols and flash bytes. Fails the test on any error.
  static SketchImage compileSketch(const std::string& name, const std::string& sketch) {
    SketchImage img;
    const AvrBuild& b = *build_;
    const fs::path src = b.dir / (name + ".cpp"), obj = b.dir / (name + ".o"),
                   elf = b.dir / (name + ".elf"), log = b.dir / (name + ".log");
    io::writeFileAtomic(src, "#include <Arduino.h>\n" + sketch);
    const std::string cc =
        "avr-g++ -x c++ " + b.flags +
        " -std=gnu++11 -fno-exceptions -fno-threadsafe-statics -Wall -Wextra -c " + src.string() +
        " -o " + obj.string();
    EXPECT_EQ(run(cc, log), 0) << cc << "\n" << tail(log);
    EXPECT_EQ(tail(log).find("warning:"), std::string::npos) << "the sketch compiles cleanly\n"
                                                             << tail(log);
    std::string link =
        "avr-gcc -mmcu=atmega2560 -Os -Wl,--gc-sections -o " + elf.string() + " " + obj.string();
    for (const fs::path& o : b.objects) link += " " + o.string();
    EXPECT_EQ(run(link + " -lm", log), 0) << tail(log);
    EXPECT_EQ(run("avr-size " + elf.string(), log), 0) << tail(log);
    std::istringstream size(tail(log));
    std::string header_line;
    std::getline(size, header_line);  // "text data bss dec hex filename"
    long text = 0, data = 0, bss = 0;
    size >> text >> data >> bss;
    img.flash = text + data;
    img.ram = data + bss;
    EXPECT_EQ(run("avr-nm -C -S " + elf.string(), b.dir / (name + ".nm")), 0);
    img.nm = tail(b.dir / (name + ".nm"), 1 << 20);
    const fs::path bin = b.dir / (name + ".bin");
    EXPECT_EQ(
        run("avr-objcopy -O binary -j .text -j .data " + elf.string() + " " + bin.string(), log), 0)
        << tail(log);
    img.flash_image = io::readFile(bin);
    return img;
  }

  /// Address of symbol `name` in the nm output; -1 if absent.
  static long symbolAddress(const std::string& nm, const std::string& name) {
    std::istringstream in(nm);
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream f(line);
      std::string addr, size, type, sym;
      f >> addr >> size >> type;
      std::getline(f >> std::ws, sym);
      if (sym == name) return std::stol(addr, nullptr, 16);
    }
    return -1;
  }

  /// Compiles the robot's sketch and checks that it fits and holds the program's table.
  static void checkRobot(const std::string& robot, double seconds, double hz, int servos) {
    ASSERT_TRUE(build_->problem.empty()) << build_->problem;
    const auto t0 = std::chrono::steady_clock::now();
    const design::RobotSpec& r = builtin(robot);
    const motion::ServoProgram p = syntheticProgram(r, seconds, hz);
    ASSERT_EQ(p.numServos(), servos);
    const std::string sketch = motion::arduinoSketch(p);
    const SketchImage img = compileSketch(robot, sketch);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "[ AVR      ] " << robot << ": " << servos << " servos, " << p.frames()
              << " frames, table " << motion::servoTableBytes(p) << " B, flash " << img.flash
              << " B of " << kMegaFlash << ", RAM " << img.ram << " B, " << s << " s\n";
    EXPECT_LT(img.flash, kMegaFlash);
    EXPECT_LT(img.flash, 256L * 1024);
    EXPECT_GT(img.flash, motion::servoTableBytes(p));  // the table is in the image
    EXPECT_LT(img.ram, kMegaRam - 2048) << "leave room for the stack";
    // The core's pin tables stay where pgm_read_byte reaches them.
    const long pins = symbolAddress(img.nm, "digital_pin_to_port_PGM");
    ASSERT_GE(pins, 0) << "the Servo library must use the core's pin tables";
    EXPECT_LT(pins, 0x10000);
    // The flash holds exactly the program's pulses, chunk by chunk, frame-major.
    const long chunk_frames = 32000 / (2L * servos);
    std::vector<long> bases;
    for (long c = 0; c * chunk_frames < p.frames(); ++c) {
      bases.push_back(symbolAddress(img.nm, "kPulses" + std::to_string(c)));
      ASSERT_GE(bases.back(), 0) << "kPulses" << c;
    }
    EXPECT_EQ(symbolAddress(img.nm, "kPulses" + std::to_string(bases.size())), -1);
    for (int k = 0; k < p.frames(); ++k) {
      const long chunk = k / chunk_frames;
      for (int j = 0; j < servos; ++j) {
        const size_t at = static_cast<size_t>(bases[static_cast<size_t>(chunk)] +
                                              2 * ((k - chunk * chunk_frames) * servos + j));
        ASSERT_LT(at + 1, img.flash_image.size());
        const int v = static_cast<unsigned char>(img.flash_image[at]) |
                      static_cast<unsigned char>(img.flash_image[at + 1]) << 8;
        ASSERT_EQ(v, p.pulse_us(k, j)) << robot << " frame " << k << " servo " << j;
      }
    }
    // The table sits after the code (.fini7), wherever its size puts its end.
    const long loop = symbolAddress(img.nm, "loop");
    ASSERT_GE(loop, 0);
    for (long base : bases) EXPECT_GT(base, loop);
  }

  static inline AvrBuild* build_ = nullptr;
};

// 12 servos, one 10 s program (500 frames): a short table.
TEST_F(ArduinoSketchCompile, BeetleSketchCompilesAndFitsTheMega) {
  checkRobot("beetle", 10.0, 1.0, 12);
}

// 17 servos for a minute (3000 frames, 102 kB): the table passes the 64 kB boundary.
TEST_F(ArduinoSketchCompile, LizardSketchCompilesAndFitsTheMega) {
  checkRobot("lizard", 60.0, 0.5, 17);
}

TEST(ArduinoSketch, PlaysThePulseTableWithTheServoLibrary) {
  const design::RobotSpec& r = builtin("beetle");
  const motion::ServoProgram p = syntheticProgram(r, 2.0, 1.0);
  motion::ArduinoOptions o;
  o.loop = false;
  o.start_delay_s = 1.5;
  const std::string s = motion::arduinoSketch(p, o);
  for (const char* needle :
       {"#include <Servo.h>", "writeMicroseconds(", "attach(kPins[s], kMinPulseUs, kMaxPulseUs)",
        "pgm_read_word_far", "millis()", "const bool kLoop = false;",
        "const unsigned long kStartDelayMs = 1500UL;", "const unsigned long kFramePeriodMs = 20UL;",
        "const uint8_t kServoCount = 12;", "const int kMinPulseUs = 500;",
        "const int kMaxPulseUs = 2500;"})
    EXPECT_NE(s.find(needle), std::string::npos) << needle;
  std::string pins = "const uint8_t kPins[kServoCount] = {2";
  for (int i = 3; i <= 13; ++i) pins += ", " + std::to_string(i);
  EXPECT_NE(s.find(pins + "};"), std::string::npos);
  for (const auto& c : p.servos) EXPECT_NE(s.find(c.joint), std::string::npos) << c.joint;
  EXPECT_NE(s.find("const uint32_t kFrameCount = " + std::to_string(p.frames()) + "UL;"),
            std::string::npos);
}

TEST(ArduinoSketch, RefusesATableThatDoesNotFit) {
  const design::RobotSpec& r = builtin("lizard");
  const motion::ServoProgram p = syntheticProgram(r, 600.0, 0.5);  // 10 minutes
  const long bytes = motion::servoTableBytes(p);
  EXPECT_EQ(bytes, 30000L * 17 * 2);
  const std::string m = errorOf([&] { motion::arduinoSketch(p); });
  EXPECT_NE(m.find(std::to_string(bytes) + " bytes"), std::string::npos) << m;
  EXPECT_NE(m.find("30000 frames x 17 servos"), std::string::npos) << m;
  const long fit = motion::maxServoTableFrames(17, {});
  EXPECT_EQ(fit, (kMegaFlash - 16384) / 34);
  EXPECT_NE(m.find(std::to_string(fit) + " frames"), std::string::npos) << m;
}

TEST(ArduinoSketch, ErrorsNameWhatIsWrong) {
  const design::RobotSpec& r = builtin("beetle");
  motion::ServoProgram p = syntheticProgram(r, 1.0, 1.0);
  motion::ServoProgram bad_pin = p;
  bad_pin.servos[3].pin = 70;
  std::string m = errorOf([&] { motion::arduinoSketch(bad_pin); });
  EXPECT_NE(m.find("'" + p.servos[3].joint + "'"), std::string::npos) << m;
  EXPECT_NE(m.find("70"), std::string::npos) << m;

  motion::ServoProgram odd_rate = p;
  odd_rate.frame_rate_hz = 60;  // 16.67 ms
  m = errorOf([&] { motion::arduinoSketch(odd_rate); });
  EXPECT_NE(m.find("60 Hz"), std::string::npos) << m;

  // attach()'s range is kept in 4 µs steps from 544 / 2400 µs: it must hold the mapping's range.
  motion::ServoProgram odd_range = p;
  odd_range.mapping.min_pulse_us = 502;
  odd_range.mapping.max_pulse_us = 2497;
  const std::string sketch = motion::arduinoSketch(odd_range);
  EXPECT_NE(sketch.find("const int kMinPulseUs = 500;"), std::string::npos);
  EXPECT_NE(sketch.find("const int kMaxPulseUs = 2500;"), std::string::npos);
  odd_range.mapping.min_pulse_us = 30;  // (544 - 30) / 4 = 128 does not fit an int8_t
  m = errorOf([&] { motion::arduinoSketch(odd_range); });
  EXPECT_NE(m.find("[36, 2912]"), std::string::npos) << m;

  motion::ArduinoOptions o;
  o.start_delay_s = -1;
  m = errorOf([&] { motion::arduinoSketch(p, o); });
  EXPECT_NE(m.find("start_delay_s"), std::string::npos) << m;
}
