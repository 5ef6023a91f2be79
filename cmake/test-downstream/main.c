/* Downstream program of the installed irb140 package: FK of the home pose, from the installed model file. */
#include <stdio.h>
#include <irb140/irb140.h>
#ifdef WITH_LCM
#include <irb140_msg_joint_state_t.h>
#endif

int main(void)
{
    irb140_model model;
    irb140_data data;
    irb140_error err;
#ifdef IRB140_MODEL_FILE
    if (irb140_model_load(IRB140_MODEL_FILE, &model, &err)) {
        fprintf(stderr, "cannot load %s\n", IRB140_MODEL_FILE);
        return 1;
    }
#else
    (void)err;
    irb140_model_reference(&model);
#endif
    double q[6] = {0}, pose[7];
    if (irb140_fk_pose(&model, &data, q, pose)) return 1;
    printf("home %.3f %.3f %.3f\n", pose[0], pose[1], pose[2]);
#ifdef WITH_LCM
    irb140_msg_joint_state_t msg = {0};
    printf("joint_state_t %d bytes\n", irb140_msg_joint_state_t_encoded_size(&msg));
#endif
    return pose[0] > 0.514 && pose[0] < 0.516 ? 0 : 1;
}
