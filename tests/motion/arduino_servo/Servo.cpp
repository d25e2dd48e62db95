// skinbot's stand-in for the Arduino Servo library (see README.md and Servo.h).
#if defined(__AVR_ATmega2560__)

#include "Servo.h"

#include <Arduino.h>
#include <avr/interrupt.h>

namespace {

const uint8_t kTimers = 4;
const uint16_t kTicksPerUs = 2;  // clk / 8 at 16 MHz
const uint16_t kFrameTicks = REFRESH_INTERVAL * kTicksPerUs;
// The pin falls an interrupt entry after the compare match: pulses measured 4.6 us long in
// simavr without this trim.
const uint16_t kTrimTicks = 9;

struct Channel {
  volatile uint8_t* port;
  uint8_t mask;
  volatile uint16_t ticks;
  volatile bool active;
};

Channel channels[MAX_SERVOS];
uint8_t channel_count = 0;
volatile int8_t current[kTimers] = {-1, -1, -1, -1};

// Ends the running pulse of timer group `g` and starts the next one, or waits for the frame's
// end after the group's last servo.
inline void onCompare(uint8_t g, volatile uint16_t& tcnt, volatile uint16_t& ocr) {
  Channel* group = channels + g * SERVOS_PER_TIMER;
  int8_t c = current[g];
  if (c < 0) {
    tcnt = 0;  // frame start
  } else if (group[c].active) {
    *group[c].port &= ~group[c].mask;
  }
  ++c;
  if (c < SERVOS_PER_TIMER && g * SERVOS_PER_TIMER + c < channel_count) {
    ocr = tcnt + group[c].ticks - kTrimTicks;
    if (group[c].active) *group[c].port |= group[c].mask;
  } else {
    const uint16_t soon = tcnt + 8;
    ocr = soon < kFrameTicks ? kFrameTicks : soon;
    c = -1;
  }
  current[g] = c;
}

void startTimer(uint8_t g) {
  const uint8_t sreg = SREG;
  cli();
  switch (g) {
    case 0:
      TCCR5A = 0;
      TCCR5B = _BV(CS51);
      TCNT5 = 0;
      OCR5A = 100;
      TIFR5 = _BV(OCF5A);
      TIMSK5 |= _BV(OCIE5A);
      break;
    case 1:
      TCCR1A = 0;
      TCCR1B = _BV(CS11);
      TCNT1 = 0;
      OCR1A = 100;
      TIFR1 = _BV(OCF1A);
      TIMSK1 |= _BV(OCIE1A);
      break;
    case 2:
      TCCR3A = 0;
      TCCR3B = _BV(CS31);
      TCNT3 = 0;
      OCR3A = 100;
      TIFR3 = _BV(OCF3A);
      TIMSK3 |= _BV(OCIE3A);
      break;
    default:
      TCCR4A = 0;
      TCCR4B = _BV(CS41);
      TCNT4 = 0;
      OCR4A = 100;
      TIFR4 = _BV(OCF4A);
      TIMSK4 |= _BV(OCIE4A);
      break;
  }
  SREG = sreg;
}

bool groupActive(uint8_t g) {
  for (uint8_t i = g * SERVOS_PER_TIMER; i < (g + 1) * SERVOS_PER_TIMER && i < channel_count; ++i)
    if (channels[i].active) return true;
  return false;
}

}  // namespace

ISR(TIMER5_COMPA_vect) { onCompare(0, TCNT5, OCR5A); }
ISR(TIMER1_COMPA_vect) { onCompare(1, TCNT1, OCR1A); }
ISR(TIMER3_COMPA_vect) { onCompare(2, TCNT3, OCR3A); }
ISR(TIMER4_COMPA_vect) { onCompare(3, TCNT4, OCR4A); }

Servo::Servo() : min_us_(MIN_PULSE_WIDTH), max_us_(MAX_PULSE_WIDTH) {
  if (channel_count < MAX_SERVOS) {
    index_ = channel_count++;
    channels[index_].ticks = DEFAULT_PULSE_WIDTH * kTicksPerUs;
    channels[index_].active = false;
  } else {
    index_ = INVALID_SERVO;
  }
}

uint8_t Servo::attach(int pin) { return attach(pin, MIN_PULSE_WIDTH, MAX_PULSE_WIDTH); }

uint8_t Servo::attach(int pin, int min_us, int max_us) {
  if (index_ == INVALID_SERVO || min_us <= 0 || max_us <= min_us) return INVALID_SERVO;
  const uint8_t port = digitalPinToPort(pin);
  if (port == NOT_A_PIN) return INVALID_SERVO;
  pinMode(pin, OUTPUT);
  digitalWrite(pin, LOW);
  min_us_ = min_us;
  max_us_ = max_us;
  const uint8_t g = index_ / SERVOS_PER_TIMER;
  const bool start = !groupActive(g);
  channels[index_].port = portOutputRegister(port);
  channels[index_].mask = digitalPinToBitMask(pin);
  channels[index_].active = true;
  if (start) startTimer(g);
  return index_;
}

void Servo::detach() {
  if (index_ != INVALID_SERVO) channels[index_].active = false;
}

void Servo::write(int value) {
  if (value < 200) {
    if (value < 0) value = 0;
    if (value > 180) value = 180;
    value = min_us_ + (long)(max_us_ - min_us_) * value / 180;
  }
  writeMicroseconds(value);
}

void Servo::writeMicroseconds(int value) {
  if (index_ == INVALID_SERVO) return;
  if (value < min_us_) value = min_us_;
  if (value > max_us_) value = max_us_;
  const uint16_t ticks = (uint16_t)value * kTicksPerUs;
  const uint8_t sreg = SREG;
  cli();
  channels[index_].ticks = ticks;
  SREG = sreg;
}

int Servo::read() {
  return (int)((long)(readMicroseconds() - min_us_) * 180 / (max_us_ - min_us_));
}

int Servo::readMicroseconds() {
  return index_ == INVALID_SERVO ? 0 : channels[index_].ticks / kTicksPerUs;
}

bool Servo::attached() { return index_ != INVALID_SERVO && channels[index_].active; }

#endif  // __AVR_ATmega2560__
