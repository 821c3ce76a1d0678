<?xml version="1.0" encoding="UTF-8"?>
<!--
  MUTANT (trees/mutants/MUTANTS.toml): WakeUp and InteractionDetected in the wrong order: the robot raises its head before anyone is there, and does not look up when someone comes.
-->
<root BTCPP_format="4" main_tree_to_execute="Idle">
  <include path="../subtrees/shapes_common.xml"/>

  <BehaviorTree ID="Idle">
    <!--
      "it will be constantly repeating the tree using a Repeat node, as the goal is to
      have long-term interaction where the robot starts from a "sleeping" position,
      interacts when a user comes, and goes back to "sleeping" position when done."
    -->
    <Repeat name="IdleForever" num_cycles="-1">
      <!--
        "the Sequence will return FAILURE, and the tree would start again thanks to the
        RetryUntilSuccessful, by putting the robot to sleep."
      -->
      <RetryUntilSuccessful name="StartAgainAsleep" num_attempts="-1">
        <Sequence name="IdleCycle">
          <!--
            "a TTSACTION Control Action node that triggers robot Text-To-Speech with
            movements. The type of robot motion to do is indicated in tags
            <mark name='doTrick trickName=sleep' />."
          -->
          <TTSAction name="GoToSleep" text="&lt;mark name='doTrick trickName=sleep' /&gt;"/>
          <!--
            "the conditional node InteractionStatusConditional waits to detect any human
            interaction": a face, a touch of the screen, or speech. Until then the
            Sequence fails and StartAgainAsleep starts the cycle over (the robot stays
            asleep).
          -->
          <!--
            "will tick the next node that makes ARI raise the head and look around."
            The paper does not name the trick; look_around is our choice.
          -->
          <TTSAction name="WakeUp" text="&lt;mark name='doTrick trickName=look_around' /&gt;"/>
          <InteractionStatusConditional name="InteractionDetected"/>
          <!--
            "As in the Parallel a failure threshold of 2 has been defined [...] thanks to
            the success threshold of 1, the tree will continue ticking the next node."
            With WatchForFace retrying, the left branch never fails, so the threshold that
            lets the timeout end the search is 1 (2 would wait for a face forever).
            The paper gives no value for "a specific time"; we use 5 s.
          -->
          <Parallel name="DetectFace" success_count="1" failure_count="1">
            <SubTree ID="WatchForFace"/>
            <Delay name="FaceTimeout" delay_msec="5000">
              <AlwaysFailure name="NoFaceInTime"/>
            </Delay>
          </Parallel>
          <!--
            "The Parallel node in this case offers two options to return a SUCCESS: Face
            is recognised [...] the robot displays the SHAPES Apps Menu [...] No face is
            recognised after 5 seconds, in such case the robot displays the SHAPES login
            page so the user can authenticate using username and password login using the
            same GoToWebAction node."
            RecogniseFace gives the recogniser 5 s; the page comes after it.
          -->
          <Fallback name="IdentifyFace">
            <Sequence name="GreetRecognisedUser">
              <SubTree ID="RecogniseFace" name="RecogniseUser" username="{username}"/>
              <GoToWebAction name="ShowAppsMenu" url="http://localhost/shapes/apps"/>
            </Sequence>
            <GoToWebAction name="ShowLoginPage" url="http://localhost/shapes/login"/>
          </Fallback>
          <!-- "The behaviour then ends by going back to sleep and starting from the beginning." -->
          <SubTree ID="WaitForInteractionEnd"/>
        </Sequence>
      </RetryUntilSuccessful>
    </Repeat>
  </BehaviorTree>

  <TreeNodesModel>
    <Action ID="TTSAction">
      <input_port name="text" type="std::string">text to say (ROS action /tts); &lt;mark name='doTrick trickName=...' /&gt; tags select a motion</input_port>
    </Action>
    <Condition ID="InteractionStatusConditional"/>
    <Condition ID="ShapesFaceConditional"/>
    <Condition ID="ShapesFaceIdentifConditional">
      <output_port name="username" type="std::string">name of the recognised person (topic /facerecognised)</output_port>
    </Condition>
    <Action ID="GoToWebAction">
      <input_port name="url" type="std::string">web page to show on the touch screen (published on /web/goto)</input_port>
    </Action>
    <SubTree ID="WatchForFace"/>
    <SubTree ID="RecogniseFace">
      <output_port name="username" type="std::string">name of the recognised person</output_port>
    </SubTree>
    <SubTree ID="WaitForInteractionEnd"/>
  </TreeNodesModel>
</root>
