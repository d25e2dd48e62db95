// skinbot's stand-in for the Arduino Servo library interface (see README.md), ATmega2560 only.
// Up to 48 servos: 12 per 16-bit timer (timers 5, 1, 3, 4 in that order), each timer sending
// its servos' pulses one after the other within a 20 ms frame.
#ifndef SKINBOT_TEST_SERVO_H
#define SKINBOT_TEST_SERVO_H

#include <inttypes.h>

#define MIN_PULSE_WIDTH 544       // default shortest pulse (us), as the Arduino library
#define MAX_PULSE_WIDTH 2400      // default longest pulse (us)
#define DEFAULT_PULSE_WIDTH 1500  // pulse of a servo before its first write (us)
#define REFRESH_INTERVAL 20000    // frame period (us)
#define SERVOS_PER_TIMER 12
#define MAX_SERVOS 48
#define INVALID_SERVO 255

class Servo {
 public:
  Servo();                  // takes the next free channel; INVALID_SERVO once all 48 are taken
  uint8_t attach(int pin);  // attach(pin, MIN_PULSE_WIDTH, MAX_PULSE_WIDTH)
  // Drives `pin` with this servo's pulse, writes clamped to [min_us, max_us]. Returns the
  // channel index, INVALID_SERVO on failure.
  uint8_t attach(int pin, int min_us, int max_us);
  void detach();
  void write(int value);  // < 200: degrees 0..180 over [min_us, max_us]; else microseconds
  void writeMicroseconds(int value);
  int read();              // degrees
  int readMicroseconds();  // microseconds
  bool attached();

 private:
  uint8_t index_;
  int16_t min_us_, max_us_;
};

#endif
