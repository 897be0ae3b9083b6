<robot name="fixed"><link name="l0"/><link name="l1"/><joint name="f" type="fixed"><parent link="l0"/><child link="l1"/></joint></robot>
