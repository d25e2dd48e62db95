#pragma once
/// An Arduino sketch that plays a servo program (motion/servo_program.h) on an Arduino Mega
/// 2560 with the Arduino Servo library: one pin per servo, the pulse table in flash, one frame
/// per ServoProgram::frame_rate_hz tick of millis().
#include <filesystem>
#include <string>

#include "motion/servo_program.h"

namespace skinbot::motion {

/// Options of arduinoSketch. Flash figures are the Mega 2560's: 256 kB of flash, 8 kB of it
/// the bootloader (boards.txt: upload.maximum_size = 253952 bytes).
struct ArduinoOptions {
  bool loop = true;                 ///< replay from frame 0 after the last frame; false: hold it
  double start_delay_s = 2.0;       ///< wait after attaching before frame 0 plays (s), [0, 3600]
  double attach_interval_s = 0.05;  ///< pause between attaching servos (s), [0, 10]: spreads
                                    ///< the servos' inrush current
  long flash_bytes = 253952;        ///< flash a sketch may use (bytes), > 0
  /// Flash kept for the program code (Arduino core, Servo library, player), bytes, >= 0;
  /// the pulse table may use flash_bytes - reserved_code_bytes.
  long reserved_code_bytes = 16384;
};

/// Bytes of the sketch's pulse table: frames × servos × 2 (one uint16_t per pulse).
long servoTableBytes(const ServoProgram& program);

/// Number of frames of `servos` servos that fit the table budget of `options`.
long maxServoTableFrames(int servos, const ArduinoOptions& options);

/// The sketch (.ino text) playing `program`: includes <Servo.h>, the pulse table as uint16_t
/// arrays in flash (read with pgm_read_word_far: it may pass the 64 kB that pgm_read_word
/// reaches), setup() attaching each servo at its first frame's pulse
/// (attach(pin, min_pulse_us, max_pulse_us)), then loop() playing one frame per period.
/// Throws Error(kBadInput) when the table does not fit (the message names its size, the budget
/// and the longest program that fits), for more than 48 servos (the Servo library's Mega
/// limit), pins outside 2..69, a frame period that is not a whole number of milliseconds, a
/// pulse range the Servo library cannot take (attach() holds [36, 2912] µs), or bad options.
std::string arduinoSketch(const ServoProgram& program, const ArduinoOptions& options = {});

/// Writes arduinoSketch atomically to `path` (the Arduino IDE wants NAME/NAME.ino).
/// Throws Error(kIo) / Error(kBadInput).
void writeArduinoSketch(const std::filesystem::path& path, const ServoProgram& program,
                        const ArduinoOptions& options = {});

}  // namespace skinbot::motion
