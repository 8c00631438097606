/* Reset and fault handling of the Cortex-M7 replay build on QEMU's mps2-an500 (docs/embedded.md):
   the vector table, the FPU switched on before any floating-point instruction, .data copied and
   .bss zeroed, the whole stack painted for the high-water mark, static constructors, main.
   Written in C so that the vector table is a plain array of link-time constants. */
#include <stdint.h>

extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _stack_bottom[], _stack_top[];
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);
int main(int argc, char** argv);
void pcdgen_fault(void);                      /* platform_semihosting.cpp: reports and exits */
void pcdgen_exit(int ok) __attribute__((noreturn));
extern const uint32_t pcdgen_stack_pattern;  /* platform_semihosting.cpp: the painted word */

/* The C start, entered from Reset_Handler with the FPU on. */
__attribute__((noreturn, used)) static void start(void) {
  /* volatile: these loops must not become memcpy/memset calls, whose frames would sit in the
     area being painted, and must stay loops the compiler cannot merge away. */
  volatile uint32_t* d = _sdata;
  for (const uint32_t* s = _sidata; d < _edata;) *d++ = *s++;
  for (volatile uint32_t* b = _sbss; b < _ebss;) *b++ = 0;
  uint32_t* sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  /* Below this frame, less a margin for the calls still to come from here. */
  for (volatile uint32_t* p = _stack_bottom; p < sp - 16;) *p++ = pcdgen_stack_pattern;
  for (void (**f)(void) = __init_array_start; f < __init_array_end; ++f) (*f)();
  pcdgen_exit(main(0, 0) == 0);
}

/* CPACR (0xE000ED88): full access to CP10 and CP11, the FPU, then barriers so that the next
   instruction sees it. Naked: the compiler may not place any instruction before this. */
__attribute__((naked, noreturn)) void Reset_Handler(void) {
  __asm__ volatile(
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b start\n");
}

static void fault_handler(void) { pcdgen_fault(); }

/* Initial SP, reset, then NMI, HardFault, MemManage, BusFault, UsageFault, 4 reserved, SVCall,
   DebugMonitor, reserved, PendSV, SysTick: every exception but reset ends the run as a failure. */
__attribute__((section(".isr_vector"), used)) const uintptr_t pcdgen_vectors[16] = {
    (uintptr_t)_stack_top,      (uintptr_t)Reset_Handler,  (uintptr_t)fault_handler, (uintptr_t)fault_handler,
    (uintptr_t)fault_handler,   (uintptr_t)fault_handler,  (uintptr_t)fault_handler, 0,
    0,                          0,                         0,                        (uintptr_t)fault_handler,
    (uintptr_t)fault_handler,   0,                         (uintptr_t)fault_handler, (uintptr_t)fault_handler,
};
