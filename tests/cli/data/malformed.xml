<mujoco><worldbody><body></mujoco>
