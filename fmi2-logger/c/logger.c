/*
 * The FMI 2.0 logger callback for the project's Rust importers (the test importer, nws-case).
 *
 * The callback is C-variadic (printf-style), which stable Rust cannot define. fmi2_c_logger
 * formats the message here and hands the finished text to the sink at the head of the
 * component environment (struct fmi2_log_target, `Target` in src/lib.rs).
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*fmi2_log_sink)(void *componentEnvironment, const char *instanceName, int status,
                              const char *category, const char *formatted);

/* Must match `Target` in src/lib.rs: the first member of every component environment. */
struct fmi2_log_target {
    fmi2_log_sink sink;
};

static void fmi2_c_logger(void *componentEnvironment, const char *instanceName, int status,
                          const char *category, const char *message, ...)
{
    struct fmi2_log_target *target = (struct fmi2_log_target *)componentEnvironment;
    char stack_buf[512];
    char *heap_buf = NULL;
    const char *text = stack_buf;
    va_list args;
    int needed;

    if (target == NULL || target->sink == NULL) {
        return;
    }
    if (message == NULL) {
        target->sink(componentEnvironment, instanceName, status, category, "");
        return;
    }
    va_start(args, message);
    needed = vsnprintf(stack_buf, sizeof stack_buf, message, args);
    va_end(args);
    if (needed < 0) {
        /* Encoding error: pass the unformatted message on rather than nothing. */
        text = message;
    } else if ((size_t)needed >= sizeof stack_buf) {
        size_t size = (size_t)needed + 1;
        heap_buf = (char *)malloc(size);
        if (heap_buf != NULL) {
            va_start(args, message);
            vsnprintf(heap_buf, size, message, args);
            va_end(args);
            text = heap_buf;
        }
        /* On allocation failure the truncated stack_buf (still NUL-terminated) is used. */
    }
    target->sink(componentEnvironment, instanceName, status, category, text);
    free(heap_buf);
}

/* Address of fmi2_c_logger, for fmi2CallbackFunctions.logger. */
void *fmi2_c_logger_ptr(void)
{
    return (void *)&fmi2_c_logger;
}
